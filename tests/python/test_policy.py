"""wingman.load_policy: the shipped and trained models as callables."""

import numpy as np
import pytest

import wingman


def test_shipped_models_load_and_act(root):
    pursuit = wingman.load_policy(root / "models" / "team-pursuit.pt")
    bait = wingman.load_policy(root / "models" / "team-bait.pt")
    assert pursuit.role == "pursuit" and bait.role == "bait"
    obs = np.random.default_rng(0).uniform(-1, 1, size=(6, 13)).astype(np.float32)
    actions = pursuit(obs)
    assert actions.dtype == np.int64 and actions.shape == (6,) and np.all((0 <= actions) & (actions < 15))
    q = pursuit.q_values(obs)
    assert q.shape == (6, 15)
    np.testing.assert_array_equal(actions, q.argmax(axis=1))
    assert pursuit(obs[2]) == actions[2]


def test_bad_models_and_observations_raise(root, tmp_path):
    with pytest.raises(ValueError, match="missing.pt"):
        wingman.load_policy(tmp_path / "missing.pt")
    junk = tmp_path / "junk.pt"
    junk.write_bytes(b"\x00" * 100)
    with pytest.raises(ValueError, match="junk.pt"):
        wingman.load_policy(junk)
    policy = wingman.load_policy(root / "models" / "pursuit.pt")
    with pytest.raises(ValueError, match=r"shape \(n, 13\)"):
        policy(np.zeros((2, 12), dtype=np.float32))
    with pytest.raises(ValueError, match="NaN"):
        policy(np.full((1, 13), np.nan, dtype=np.float32))
