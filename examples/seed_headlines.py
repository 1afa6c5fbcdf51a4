#!/usr/bin/python3
"""The seed report's headline numbers from Python: its scan's completed count, the fixed points of
its two example gaits and their stability, and a figure (survivors.png: how many initial heights
survive 10 touchdowns at each energy and touchdown angle, the example gaits marked)."""
import matplotlib.pyplot as plt
import slipwalk

scan = slipwalk.scan()  # the seed's 40 x 30 x 25 scan: 2 strides, then 10 touchdowns
print(int((scan.status == 0).sum()), "of", scan.status.size, "configurations complete 2 strides")
for energy, alpha in ((839, 1.068), (812, 1.236)):
    for g in slipwalk.fixed_points(energy, alpha, records=True):
        print(f"E = {energy} J, alpha = {alpha}: y* = {g['y']:.10f} m, vy* = {g['vy']:+.2e} m/s, "
              f"|lambda| = {g['max_modulus']:.5f}, {'stable' if g['stable'] else 'unstable'}")
(scan.steps_survived == 10).sum("y0_index").plot(x="energy", y="alpha", cbar_kwargs={"label": "heights surviving"})
plt.plot([839, 812], [1.068, 1.236], "w*", markersize=12)
plt.savefig("survivors.png", dpi=72)
