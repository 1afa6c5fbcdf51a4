#!/usr/bin/python3
"""One walk in detail from Python: the seed's "stable" example for 30 steps, its VLO heights
stride by stride (the oscillation that grows until the walk ends in flight), and the double hump
of each leg's vertical ground reaction force (walk_forces.png)."""
import matplotlib.pyplot as plt
import slipwalk

ds = slipwalk.walk(839, 1.068, y0=0.995, steps=30, trajectory=True)
print(f"{ds.attrs['status']} after {ds.attrs['steps_taken']} steps, {ds.attrs['strides']} strides, "
      f"largest energy error {ds.attrs['max_energy_error']:.1e}")
vlo = ds.where(ds.event_kind == 1, drop=True)
for stride, y, vy in zip(vlo.event_count.values, vlo.event_y.values, vlo.event_vy.values):
    print(f"  VLO {int(stride):2d}: y = {y:.6f} m, vy = {vy:+.6f} m/s")
for leg in ds.leg.values:
    plt.plot(ds.t, ds.grf_vertical.sel(leg=leg), label=f"leg {leg}")
plt.xlabel("t [s]"), plt.ylabel("vertical ground reaction force [N]"), plt.legend()
plt.savefig("walk_forces.png", dpi=72)
