"""The package itself: what it exports, its stubs against the extension, its docstrings."""

import ast
import inspect
import pathlib

import sbcorla
from sbcorla import _sbcorla


def test_all_names_exist():
    for name in sbcorla.__all__:
        assert hasattr(sbcorla, name), name
    assert sbcorla.__version__.count(".") == 2


def test_the_stubs_describe_the_extension():
    package = pathlib.Path(sbcorla.__file__).parent
    assert (package / "py.typed").exists()
    tree = ast.parse((package / "_sbcorla.pyi").read_text())
    stubbed = {node.name for node in tree.body if isinstance(node, (ast.ClassDef, ast.FunctionDef))}
    public = {name for name in dir(_sbcorla) if not name.startswith("_")}
    assert stubbed == public
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            members = {n.name for n in node.body if isinstance(n, ast.FunctionDef)} | {
                n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
            actual = {m for m in dir(getattr(_sbcorla, node.name)) if not m.startswith("_")}
            if node.name != "InputError":  # an exception: its attributes are set when raised
                assert members - {"__init__", "__len__"} == actual, node.name


def test_public_functions_are_documented():
    for name in sbcorla.__all__:
        value = getattr(sbcorla, name)
        if inspect.isfunction(value) or (inspect.isclass(value) and value.__module__ == "sbcorla"):
            assert value.__doc__ and value.__doc__.strip(), name
