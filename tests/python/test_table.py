def test_table_exposed(core):
    t = core.fap_table()
    assert len(t) == 68
    assert t[2]["name"] == "open_jaw" and t[2]["unit"] == "MNS" and t[2]["fdp"] == "2.1"
    assert t[5]["mirror"] == 7
    assert core.VISEMES[1] == "p_b_m" and core.EXPRESSIONS[6] == "surprise"
