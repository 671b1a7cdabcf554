"""One version constant; every id and the docstring history follow it."""

from __future__ import annotations

import sys

import gymnasium

import ssl_env
from ssl_env.version import ENV_NAME, ENV_VERSION, GYM_FLAT_ID, GYM_ID


def test_ids_derive_from_the_version() -> None:
    v = ENV_VERSION
    assert f"ssl_pass_v{v}" == ENV_NAME
    assert (f"ssl_env/PassSelect-v{v}", f"ssl_env/PassSelectFlat-v{v}") == ssl_env.GYM_IDS
    assert (GYM_ID, GYM_FLAT_ID) == ssl_env.GYM_IDS
    assert ssl_env.SslParallelEnv.metadata["name"] == ENV_NAME
    registry = gymnasium.envs.registration.registry
    for gym_id in ssl_env.GYM_IDS:
        assert gym_id in registry
    # v0 named nine different behaviours: not registered any more
    assert "ssl_env/PassSelect-v0" not in registry
    # v1 (before re-planning, own bang-bang paths, the adaptive solver) is not either
    assert "ssl_env/PassSelect-v1" not in registry


def test_version_history_lists_the_current_version_once() -> None:
    doc = sys.modules["ssl_env.version"].__doc__ or ""
    history = doc[doc.index("Version history") :]
    entries = [line for line in history.splitlines() if line.startswith("* v")]
    assert entries[0].startswith(f"* v{ENV_VERSION} ")
    versions = [line.split()[1] for line in entries]
    assert len(versions) == len(set(versions))  # every version once, newest first
    assert versions == sorted(versions, key=lambda s: -int(s[1:]))
    env_doc = sys.modules["ssl_env.env"].__doc__ or ""
    assert env_doc.splitlines()[0].endswith(f"(``{ENV_NAME}``).")
    assert ":mod:`ssl_env.version`" in env_doc[env_doc.index("Version history") :]
