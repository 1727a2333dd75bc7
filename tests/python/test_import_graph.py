"""The stored rig's data layer (blender/properties.py) imports none of the modules that act on
it, so properties -> preview -> rig_store -> properties is no cycle (rig_events wires them)."""

import ast
from pathlib import Path

import fapmuscle

BLENDER = Path(fapmuscle.__file__).parent / "blender"


def imported_siblings(path):
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            names |= {node.module} if node.module else {a.name for a in node.names}
    return names


def test_properties_imports_no_module_of_the_blender_package():
    assert imported_siblings(BLENDER / "properties.py") == set()


def test_rig_store_and_preview_do_not_import_each_other_back():
    assert "preview" not in imported_siblings(BLENDER / "rig_store.py")
