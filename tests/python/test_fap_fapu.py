import pytest

POINTS = {
    "3.1": (30, 0, 10.24), "3.3": (30, 0, 0), "3.2": (-30, 0, 10.24), "3.4": (-30, 0, 0),
    "3.5": (30, 0, 5), "3.6": (-30, 0, 5), "9.15": (0, -5, -46.2), "2.2": (0, -4, -76.92),
    "8.3": (25.6, 0, -80), "8.4": (-25.6, 0, -80),
}


def test_fapu_from_points_is_distance_over_1024(core):
    f = core.fapu_from_points(POINTS)
    assert set(f) == {"MNS", "MW", "ES", "ENS", "IRISD", "AU"}
    assert f["ES"] == pytest.approx(60 / 1024)
    assert f["IRISD"] == pytest.approx(10.24 / 1024)
    assert f["ENS"] == pytest.approx(51.2 / 1024)
    assert f["MNS"] == pytest.approx(30.72 / 1024)
    assert f["MW"] == pytest.approx(51.2 / 1024)
    assert f["AU"] == 1e-5


def test_fapu_missing_point_is_named(core):
    pts = dict(POINTS)
    del pts["9.15"]
    with pytest.raises(ValueError, match="FAPU ENS needs feature point 9.15"):
        core.fapu_from_points(pts)


def test_read_fdp_alice(core, shared_data):
    d = core.read_fdp(str(shared_data / "fap" / "xface" / "alice.fdp"))
    assert d["fapu0"] == {"ENS0": 51, "ES0": 69, "IRISD0": 16, "MNS0": 30, "MW0": 50}
    assert d["fapu"]["ES"] == pytest.approx(69 / 1024) and d["fapu"]["AU"] == 1e-5
    assert d["skin_mesh"] == "alice.wrl_3"
    assert d["feature_points"]["2.1"] == 2395
    assert d["feature_points"]["2.10"] == 414
    assert d["feature_points_by_mesh"]["alice.wrl_1"]["3.5"] >= 0
    jaw = d["points"][0]
    assert jaw["name"] == "2.1" and jaw["influences"][0]["fap"] == 3  # open_jaw
    assert d["translation"] == (0, -1, -659) or list(d["translation"]) == [0, -1, -659]


def test_read_fdp_errors(core, tmp_path):
    p = tmp_path / "bad.fdp"
    p.write_text("<xfdp>\n<head>\n</xfdp>\n")
    with pytest.raises(core.FapFormatError, match=r"bad\.fdp:3: </xfdp> closes <head> \(line 2\)"):
        core.read_fdp(str(p))
    with pytest.raises(FileNotFoundError):
        core.read_fdp(str(tmp_path / "none.fdp"))
