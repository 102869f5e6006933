"""The replay benchmark plays the sample recording at max rate and reports its figures."""
import pytest


@pytest.mark.system
def test_bench_replay_plays_the_sample_and_gives_figures():
    from avionics_cli.bench import bench_replay

    rows = bench_replay(quick=True)
    assert [r["name"] for r in rows] == ["replay_max_rate_messages_per_s", "replay_max_rate_speedup"]
    assert all(r["value"] > 0 for r in rows)
