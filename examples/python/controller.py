"""A controller written in Python closing the loop on the stepping simulation: an on/off
(bang-bang) stroke controller with hysteresis on the prototype, ticking every millisecond.

    python examples/python/controller.py
"""

import smasim

TARGET = 1.0e-3  # stroke, m
BAND = 0.05e-3  # hysteresis, m
ON = 4.0  # A at the terminals (7 parallel paths)

sc = smasim.example("prototype", set={"simulation.duration": "2 s"})
sim = sc.simulation()
on = True
while sim.time < sim.duration - 1e-12:
    s = sim.sample()
    if s["stroke_m"] > TARGET + BAND or s["temperature_C"] > 150.0:
        on = False
    elif s["stroke_m"] < TARGET - BAND:
        on = True
    sim.set_current(ON if on else 0.0)
    sim.advance_to(sim.time + 1e-3)
r = sim.finish()
late = r.trace["stroke_m"][r.trace["time_s"] > 0.5]
print(r)
print(f"stroke after 0.5 s: {late.min() * 1e3:.3f} to {late.max() * 1e3:.3f} mm (target {TARGET * 1e3:.3f} mm), "
      f"energy {r.summary['energy_J']:.2f} J")
