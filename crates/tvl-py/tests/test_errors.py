"""Bad files raise ModelError with the diagnostics of `tvl check --format
json`: the same codes, severities, lines, columns and messages; nothing
crashes the interpreter."""

import pathlib
import warnings

import pytest

import tvl
from conftest import ROOT, cli_diagnostics, rel

BAD = {
    "unknown_unit.tvl": "track t {\n  mass_spring m mass=1kg k=8MPA damp=10%\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load m 1kN\n}\n",
    "syntax.tvl": "track t {\n  mass m mass==1kg\n",
    "range.tvl": "track t {\n  mass_spring m mass=-1kg k=8MN/m damp=15\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load m 1kN\n}\n",
    "unknown_name.tvl": "track t {\n  mass_spring m mass=1kg k=8MN/m\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load q 1kN\n}\ncompare t against u\n",
    "empty.tvl": "",
    "unicode.tvl": "track t {\n  mass m mass=1kg  # é ü 漢\n  layer b thickness=1m rho=1kg/m3 E=1GPa dämp=1\n}\n",
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_text_raises_model_error_like_check(tmp_path, monkeypatch, name):
    monkeypatch.chdir(tmp_path)
    (tmp_path / name).write_text(BAD[name], encoding="utf-8")
    with pytest.raises(tvl.ModelError) as e:
        tvl.load(name)
    want = cli_diagnostics_in(tmp_path, name)
    got = [(d.file, d.code, d.severity, d.line, d.column, d.message, d.help) for d in e.value.diagnostics]
    assert got == want
    assert e.value.errors, "a ModelError has at least one error"
    # str() is the rendered text of every diagnostic.
    s = str(e.value)
    for d in e.value.diagnostics:
        assert d.rendered in s and d.code in d.rendered
    # loads() of the same text under the same name gives the same diagnostics.
    with pytest.raises(tvl.ModelError) as e2:
        tvl.loads(BAD[name], name=name)
    assert [(d.code, d.line, d.column, d.message) for d in e2.value.diagnostics] == [w[1:2] + w[3:6] for w in want]


def cli_diagnostics_in(folder, *names):
    import json
    import subprocess

    from conftest import tvl_bin

    p = subprocess.run([tvl_bin(), "check", "--format", "json", *names], cwd=folder, capture_output=True, text=True)
    return [
        (d["file"], d["code"], d["severity"], d["line"], d["column"], d["message"], d.get("help"))
        for d in json.loads(p.stdout)["diagnostics"]
    ]


def test_invalid_utf8_and_binary(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "latin1.tvl").write_bytes("track t { mass m mass=1kg # caf\xe9\n}\n".encode("latin-1"))
    (tmp_path / "nul.tvl").write_bytes(b"\x00\x01\x02track")
    for n in ("latin1.tvl", "nul.tvl"):
        with pytest.raises(tvl.ModelError) as e:
            tvl.load(n)
        got = [(d.file, d.code, d.severity, d.line, d.column, d.message, d.help) for d in e.value.diagnostics]
        assert got == cli_diagnostics_in(tmp_path, n)


def test_io_errors_are_model_errors_and_os_errors(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "folder.tvl").mkdir()
    for name, os_type in (("missing.tvl", FileNotFoundError), ("folder.tvl", OSError)):
        with pytest.raises(tvl.FileError) as e:
            tvl.load(name)
        assert isinstance(e.value, tvl.ModelError) and isinstance(e.value, os_type)
        got = [(d.file, d.code, d.severity, d.line, d.column, d.message, d.help) for d in e.value.diagnostics]
        assert got == cli_diagnostics_in(tmp_path, name)
        assert str(e.value) == e.value.diagnostics[0].message
    with pytest.raises(TypeError):
        tvl.loads(b"track")
    with pytest.raises(ValueError, match="allow_paths"):
        tvl.loads("", allow_paths=[tmp_path / "nope"])


# Every 8th file of the fuzz corpus of the checker (about 280 of its
# hostile inputs; all of them cost minutes): the package agrees with
# `tvl check` on each.
CORPUS = sorted((ROOT / "fuzz" / "corpus" / "check").glob("*"))[::8]


def _same(d):
    """A diagnostic to compare: the reason a plugin was not loaded differs
    by design (the package runs no plugin code; the command says how to
    allow it)."""
    if d[1] == "tvl::warning::plugin_not_loaded":
        return d[:5] + (d[5].split(" was not loaded")[0], d[6])
    if d[1] == "tvl::unknown_name" and d[5].startswith("no track named"):
        # The checker suggests among the track names in hash order: between
        # two equally close names (alt1, alt2 for alt3) each run may pick
        # another, in the command as here. Compared without the suggestion.
        return d[:6]
    return d


def test_fuzz_corpus_agrees_with_check():
    if not CORPUS:
        pytest.skip("no corpus")
    files = [rel(p) for p in CORPUS]
    want = []
    # The command reads at most a few thousand names per run comfortably.
    for i in range(0, len(files), 500):
        want += cli_diagnostics(*files[i : i + 500])
    got = []
    for f in files:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                m = tvl.load(f)
            diags = m.warnings
        except tvl.ModelError as e:
            diags = e.diagnostics
        got += [(d.file, d.code, d.severity, d.line, d.column, d.message, d.help) for d in diags]
    assert [_same(d) for d in got] == [_same(d) for d in want]


def test_warnings_go_through_the_warnings_module():
    text = (ROOT / "examples" / "table1.tvl").read_text().replace("s=20MN/m3", "s=0.02")
    with pytest.warns(tvl.TvlWarning, match="tvl::warning::implausible"):
        m = tvl.loads(text, name="implausible.tvl")
    assert [w.code for w in m.warnings] == ["tvl::warning::implausible"]
    assert m.warnings[0].severity == "warning" and m.warnings[0].line > 0


def test_solve_error_is_a_diagnostic():
    # An undamped resonance exactly on a grid frequency: singular.
    text = "track t {\n  mass_spring m mass=1kg f0=20Hz\n  spread angle=0deg area=1m2\n  rock r rho=2700kg/m3 cp=5000m/s\n  load m 1N\n}\n"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = tvl.loads(text, name="singular.tvl")
    for spectra in (True, False):
        with pytest.raises(tvl.SolveError, match="20 Hz") as e:
            m.solve(spectra=spectra)
        assert [d.code for d in e.value.diagnostics] == ["tvl::singular"]
        assert e.value.diagnostics[0].line == 1  # the track it names
