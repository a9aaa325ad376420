import sys, pathlib
src, dt, dst = sys.argv[1], float(sys.argv[2]), sys.argv[3]
lines = pathlib.Path(src).read_text().splitlines()
i = lines.index("scene:")
lines.insert(i + 1, f"  physics: {{time_step_s: {dt}}}")
pathlib.Path(dst).write_text("\n".join(lines) + "\n")
