# Issue 28's switch check: plate_transport with the oracle 'paper+untried_pairs_first' (every
# switch off but the one named). Written by make_tasks.py.
extends: ../../../../../tasks/plate_transport.yaml
name: plate_transport
planner:
  options:
    oracle:
      bridge_components: false
      reachable_sources_first: false
      goal_parts_first: false
      islands_from_progress: false
      bystanders_stay: false
      retire_reached_islands: false
      reachable_sources_only: false
      islands_need_a_way_in: false
      untried_pairs_first: true
