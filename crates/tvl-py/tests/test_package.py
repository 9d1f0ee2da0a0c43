"""The package's surface: what ``import tvl`` offers, whatever module holds it.

The Pythonic layer is several modules (python/tvl/_*.py); users, the type
stub, reprs, tracebacks and pickles see only ``tvl``.
"""

import ast
import io
import pathlib
import pickle

import tvl

STUB = pathlib.Path(tvl.__file__).with_name("__init__.pyi")


def test_all_is_what_the_stub_declares():
    tree = ast.parse(STUB.read_text(encoding="utf-8"))
    declared = [n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))]
    assert sorted(tvl.__all__) == sorted(declared)
    for name in tvl.__all__:
        assert hasattr(tvl, name), name


def test_public_names_belong_to_tvl():
    for name in tvl.__all__:
        obj = getattr(tvl, name)
        assert obj.__module__ == "tvl", (name, obj.__module__)
        assert repr(obj).startswith(("<class 'tvl.", "<function ")), repr(obj)


def test_pickles_name_only_tvl():
    # A pickle names the functions that remake a model and a result; they are
    # found in `tvl` itself, so pickles do not depend on the package's layout.
    result = tvl.load("examples/table1.tvl").solve()
    for obj in (result.model, result):
        found = []

        class Recording(pickle.Unpickler):
            def find_class(self, module, name):
                found.append((module, name))
                return super().find_class(module, name)

        again = Recording(io.BytesIO(pickle.dumps(obj))).load()
        assert type(again) is type(obj)
        assert found and all(module == "tvl" for module, _ in found), found


def test_file_errors_read_as_tvl_errors(tmp_path):
    try:
        tvl.load(tmp_path / "missing.tvl")
    except FileNotFoundError as e:
        assert isinstance(e, tvl.FileError)
        assert type(e).__module__ == "tvl"
    else:
        raise AssertionError("no error for a missing file")
