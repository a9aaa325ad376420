"""A drawing of a planner's skill graph: nodes by skill, connector edges, the solution path."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")  # files only; no display here or in CI
import matplotlib.pyplot as plt
import networkx as nx

from mosaic_spec.planners.graph import GOAL, START, SkillGraph

__all__ = ["draw_graph"]


def _networkx(graph: SkillGraph) -> nx.MultiDiGraph:
    g = nx.MultiDiGraph()
    g.add_nodes_from([*graph.nodes, GOAL])
    for edge in graph.edges():
        g.add_edge(edge.source, edge.target, edge=edge)
    return g


def draw_graph(graph: SkillGraph, path: Path, title: str = "") -> None:
    """Write a PNG of the graph; the best start-to-goal path, if any, is drawn thick and red."""
    g = _networkx(graph)
    skills = sorted({n.skill for n in graph.generator_nodes() if n.skill})
    palette = plt.get_cmap("tab10")
    colour = {s: palette(i % 10) for i, s in enumerate(skills)}
    pos: dict[str, Any] = nx.spring_layout(nx.Graph(g), seed=0, k=0.8)
    fig, ax = plt.subplots(figsize=(9, 7), dpi=110)
    chain = graph.cheapest_chain() or []
    on_path = {(e.source, e.target) for e in chain}
    edge_list = list(g.edges(data=True))
    plain = [(u, v) for u, v, _ in edge_list if (u, v) not in on_path]
    nx.draw_networkx_edges(g, pos, edgelist=plain, ax=ax, edge_color="0.6", arrows=True,
                           arrowsize=10, width=1.0, connectionstyle="arc3,rad=0.08")
    nx.draw_networkx_edges(g, pos, edgelist=list(on_path), ax=ax, edge_color="crimson",
                           arrows=True, arrowsize=16, width=3.0)
    for skill in skills:
        keys = [n.key for n in graph.generator_nodes() if n.skill == skill]
        nx.draw_networkx_nodes(g, pos, nodelist=keys, ax=ax, node_color=[colour[skill]],
                               node_size=160, label=f"{skill} node")
    nx.draw_networkx_nodes(g, pos, nodelist=[START], ax=ax, node_color="black", node_size=320,
                           node_shape="s", label="start")
    nx.draw_networkx_nodes(g, pos, nodelist=[GOAL], ax=ax, node_color="gold", node_size=420,
                           node_shape="*", label="goal")
    labels = {(u, v): d["edge"].skill or "" for u, v, d in edge_list if (u, v) in on_path}
    nx.draw_networkx_edge_labels(g, pos, edge_labels=labels, ax=ax, font_size=8)
    ax.set_title(title or "mosaic graph")
    ax.legend(loc="best", fontsize=8, scatterpoints=1)
    ax.axis("off")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
