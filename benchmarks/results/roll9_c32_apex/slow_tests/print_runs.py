"""pytest plugin (roll9, not part of the project): print the summaries of the rolling runs a test module cached."""
import sys
import time


def pytest_sessionstart(session):
    session._c0 = time.process_time()


def pytest_sessionfinish(session, exitstatus):
    for name, mod in list(sys.modules.items()):
        if name.endswith("test_fe_roll_mpm") and hasattr(mod, "_RUNS"):
            for key, r in mod._RUNS.items():
                s = r.summary()
                print(f"\nRUN {key}: cells {r.case.cells_per_diameter} smoothing {r.case.controls.smoothing} "
                      f"particles {s['n_particles']} steps {s['n_steps']} steady {s['reached']} "
                      f"(change {100 * s['relative_change']:.1f} %) s/d {s['sinkage_ratio']:.4f} "
                      f"peak {s['peak_sinkage_ratio']:.4f} F/Q {s['force_ratio']:.3f} slip {s['slip']:+.3f} "
                      f"heap {s['heap_front_m']:.3f} m inertia {s['inertia_ratio']:.1e} wall {s['wall_time_s']:.0f} s")
    print(f"\nSESSION CPU {time.process_time() - session._c0:.0f} s")
