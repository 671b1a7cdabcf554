"""keepaway_3v2: no shoot action, and every pass candidate targets the play region."""

import numpy as np

import ssl_env
from ssl_env.decision import REGION_CANDIDATE_MARGIN


def test_keepaway_candidates_stay_in_the_region_and_the_heuristic_keeps_the_ball() -> None:
    env = ssl_env.parallel_env("keepaway_3v2")
    x0, x1, y0, y1 = env.config.region
    k = env.config.n_candidates
    held = []
    for seed in range(6):
        _, infos = env.reset(seed=seed)
        while env.agents:
            for a in env.agents:
                info = infos[a]
                if info["is_carrier"]:
                    assert info["action_mask"][k] == 0  # no shoot in keepaway
                    slots = env._decision.slots[env.agents.index(a)]
                    t = slots.target[slots.valid]
                    m = REGION_CANDIDATE_MARGIN - 1e-9
                    assert np.all((t[:, 0] >= x0 + m) & (t[:, 0] <= x1 - m))
                    assert np.all((t[:, 1] >= y0 + m) & (t[:, 1] <= y1 - m))
            _, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
        held.append(next(iter(infos.values()))["stats"]["possession_time"])
    # before the region rule the heuristic lost the ball within about 5 s on average
    assert float(np.mean(held)) > 7.0
