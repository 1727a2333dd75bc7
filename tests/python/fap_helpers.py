"""Helpers for the FAP tests: mask lines and the shared .fap files."""


def mask_line(faps, tokens=68):
    bits = ["0"] * tokens
    for f in faps:
        bits[f - 1] = "1"
    return " ".join(bits)


def shared_fap_files(shared_data):
    files = sorted((shared_data / "fap").rglob("*.fap"))
    assert len(files) > 150, f"expected the ~170 shared .fap files, found {len(files)}"
    return files
