"""roll9: on the cohesive thesis soil (phi = 0: DP has no apex) block-elastic-apex must equal block-elastic."""
import time
import numpy as np
from terramech.fe.roll.cases import RollingCase, rolling_controls, run_rolling

c0 = time.process_time()
kw = dict(cells_per_diameter=8, length=1.8, run_time=480.0, frames=0, records=200)
a = run_rolling(RollingCase(controls=rolling_controls(smoothing="block-elastic"), **kw))
b = run_rolling(RollingCase(**kw))
print("smoothings", a.case.controls.smoothing, b.case.controls.smoothing)
for name in ("sinkage", "horizontal_force", "vertical_force", "angular_velocity", "kinetic_energy"):
    x, y = getattr(a, name), getattr(b, name)
    print(name, "max |diff|", float(np.max(np.abs(x - y))), "max |x|", float(np.max(np.abs(x))))
print("steady", a.steady.sinkage_ratio, b.steady.sinkage_ratio, a.steady.force_ratio, b.steady.force_ratio)
print("CPU", time.process_time() - c0)
