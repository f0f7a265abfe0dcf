"""docs/results: the committed pages are exactly what workflow/scripts/results_pages.py makes from
the committed tables, every number of a page comes from a table, every table has its record, and
README.md is a guide that reaches them."""
import importlib.util
import re
import shutil

import pytest

from conftest import ROOT

spec = importlib.util.spec_from_file_location("results_pages",
                                              ROOT / "workflow/scripts/results_pages.py")
RP = importlib.util.module_from_spec(spec)
spec.loader.exec_module(RP)

DOCS = ROOT / "docs" / "results"
RECORD = {"title": "t", "command": "python -m x", "source": "results/x.csv", "origin": "recorded",
          "measured": {"date": "2026-01-02", "git_revision": "abc1234", "machine": "m"}}


def write_record(path, **changes):
    import yaml
    rec = dict(RECORD, **changes)
    path.write_text(yaml.safe_dump(rec, sort_keys=False))


def tiny_docs(tmp_path):
    docs = tmp_path / "docs"
    for sub in ("data", "figures", "templates", "snippets"):
        (docs / sub).mkdir(parents=True)
    (docs / "data" / "t.csv").write_text("name,value,ci\na,1.5,x|y\nb,2.25,\n")
    write_record(docs / "data" / "t.yaml")
    return docs


def test_the_committed_pages_are_what_the_generator_makes():
    pages = RP.build()
    assert len(pages) >= 9
    for path, text in pages.items():
        assert path.read_text() == text, f"{path.relative_to(ROOT)} is out of date: run ./run docs"
    known = set(pages)
    assert [p for p in DOCS.glob("*.md") if p not in known] == []


def test_a_table_a_value_and_the_provenance_line(tmp_path):
    docs = tiny_docs(tmp_path)
    (docs / "templates" / "p.md").write_text(
        "# P\n\nb is {{value: t/b/value}}.\n\n{{table: t}}\n")
    text = RP.build(docs, readme=tmp_path / "none.md")[docs / "p.md"]
    assert "b is 2.25." in text
    assert "| name | value | ci |\n|---|---|---|\n| a | 1.5 | x\\|y |\n| b | 2.25 |  |" in text
    assert ("*Table `data/t.csv`: `python -m x`; recorded from its output, `results/x.csv`; "
            "measured 2026-01-02 at `abc1234` on m.*") in text


def test_a_row_is_found_by_its_first_columns(tmp_path):
    docs = tiny_docs(tmp_path)
    (docs / "data" / "t.csv").write_text("s,mu,D\nf,0,-1\nf,0.3,+2\nr,0.3,+3\n")
    (docs / "templates" / "p.md").write_text("{{value: t/f;0.3/D}} {{value: t/r/D}}\n")
    assert "+2 +3" in RP.build(docs, readme=tmp_path / "none.md")[docs / "p.md"]
    (docs / "templates" / "p.md").write_text("{{value: t/f/D}}\n")
    with pytest.raises(RP.PageError, match=r"p.md: value t/f/D: 2 rows with s = 'f'"):
        RP.build(docs, readme=tmp_path / "none.md")


@pytest.mark.parametrize("template, message", [
    ("{{table: missing}}\n", r"table missing: .*missing.csv is missing"),
    ("{{value: t/a/nocol}}\n", r"no column 'nocol' in t.csv"),
    ("{{value: t/zzz/value}}\n", r"0 rows with name = 'zzz'"),
    ("{{tabel: t}}\n", r"a placeholder is not understood"),
    ("{{figure: f}}\n", r"figure f: .*f.png is missing"),
])
def test_a_bad_placeholder_is_one_line_naming_it(tmp_path, template, message):
    docs = tiny_docs(tmp_path)
    (docs / "templates" / "p.md").write_text(template)
    with pytest.raises(RP.PageError, match=message) as err:
        RP.build(docs, readme=tmp_path / "none.md")
    assert "\n" not in str(err.value)


def test_a_record_without_provenance_is_refused(tmp_path):
    docs = tiny_docs(tmp_path)
    write_record(docs / "data" / "t.yaml", measured={"date": "2026-01-02"})
    (docs / "templates" / "p.md").write_text("{{table: t}}\n")
    with pytest.raises(RP.PageError, match=r"missing measured.git_revision, measured.machine"):
        RP.build(docs, readme=tmp_path / "none.md")


def test_readme_blocks_come_from_snippets(tmp_path):
    docs = tiny_docs(tmp_path)
    (docs / "templates" / "p.md").write_text("x\n")
    (docs / "snippets" / "ans.md").write_text("a is {{value: t/a/value}}\n")
    readme = tmp_path / "README.md"
    readme.write_text("top\n<!-- generated: ans from s -->\nstale\n<!-- end generated: ans -->\nend\n")
    out = RP.build(docs, readme=readme)[readme]
    assert out == "top\n<!-- generated: ans from s -->\na is 1.5\n<!-- end generated: ans -->\nend\n"
    readme.write_text("<!-- generated: ans from s -->\nstale\n")
    with pytest.raises(RP.PageError, match="no closing line"):
        RP.build(docs, readme=readme)


def test_refresh_copies_the_source_and_stamps_the_record(tmp_path):
    import yaml
    docs = tiny_docs(tmp_path)
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "x.csv").write_text("name,value,ci\nc,3,\n")
    assert RP.refresh(["t"], docs=docs, root=tmp_path, today="2026-02-03") == ["t"]
    assert (docs / "data" / "t.csv").read_text() == "name,value,ci\nc,3,\n"
    rec = yaml.safe_load((docs / "data" / "t.yaml").read_text())
    assert rec["origin"] == "copied" and rec["measured"]["date"] == "2026-02-03"
    (tmp_path / "results" / "x.csv").unlink()
    with pytest.raises(RP.PageError, match=r"results/x.csv is missing; make it first: python -m x"):
        RP.refresh(["t"], docs=docs, root=tmp_path)


def test_check_mode_finds_a_stale_page(tmp_path, capsys):
    docs = tmp_path / "docs" / "results"
    shutil.copytree(DOCS, docs)
    readme = tmp_path / "README.md"
    shutil.copyfile(ROOT / "README.md", readme)
    assert RP.main(["--check"], docs=docs, readme=readme) == 0
    (docs / "limits.md").write_text("edited by hand\n")
    assert RP.main(["--check"], docs=docs, readme=readme) == 1
    assert "limits.md is out of date" in capsys.readouterr().err
    assert RP.main([], docs=docs, readme=readme) == 0
    assert RP.main(["--check"], docs=docs, readme=readme) == 0


# --- every number of a page comes from a table -------------------------------------------------

CODE = re.compile(r"`[^`]*`")
PLACEHOLDER = re.compile(r"\{\{[^}]*\}\}")
LINK_TARGET = re.compile(r"\]\([^)]*\)")
# citations and names that carry digits but are not results
ALLOWED = re.compile(r"\b(19|20)\d\d\b|\b2D\b|\b3D\b|AR\(1\)|epsd2|Fig\. \d(-\d)?")


def prose_digits(text):
    for k, line in enumerate(text.splitlines(), 1):
        stripped = ALLOWED.sub("", LINK_TARGET.sub("]", PLACEHOLDER.sub("", CODE.sub("", line))))
        if re.search(r"\d", stripped):
            yield k, line.strip()


@pytest.mark.parametrize("template", sorted((DOCS / "templates").glob("*.md")) +
                         sorted((DOCS / "snippets").glob("*.md")), ids=lambda p: p.name)
def test_the_prose_of_a_template_has_no_number_of_its_own(template):
    found = list(prose_digits(template.read_text()))
    assert found == [], f"{template.name}: numbers not from a table: {found[:3]}"


def test_the_number_check_catches_a_typed_number():
    assert list(prose_digits("D was 0.093 here")) == [(1, "D was 0.093 here")]
    assert list(prose_digits("see `mu_r = 0.3` and {{value: a/b/c}} (Vanel 1999)")) == []


def test_every_table_and_figure_has_its_record():
    for data in sorted((DOCS / "data").glob("*.csv")) + sorted((DOCS / "figures").glob("*.png")):
        RP.read_record(data.with_suffix(".yaml"))


# --- README: a guide that reaches the results ---------------------------------------------------

def test_readme_is_a_short_guide():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 300
    for heading in ("## The answer", "## Set-up", "## Running a study", "## One pile by hand",
                    "## Editing a deck", "## Comparing engines", "## The run-directory contract",
                    "## Where things live", "## Results"):
        assert heading in text, heading
    typed = re.sub(r"<!-- generated: .*?<!-- end generated: \S+ -->", "", text, flags=re.S)
    assert not re.search(r"\b20\d\d-\d\d-\d\d\b", typed), "README carries a dated row"


def test_every_relative_link_of_the_docs_resolves():
    files = [ROOT / "README.md", ROOT / "config" / "README.md", ROOT / "docs" / "architecture.md",
             *DOCS.glob("*.md")]
    for md in files:
        for target in re.findall(r"\]\(([^)#\s]+)[^)]*\)", md.read_text()):
            if "://" in target:
                continue
            assert (md.parent / target).exists(), f"{md.relative_to(ROOT)}: link {target} is broken"


def test_readme_links_each_results_page():
    text = (ROOT / "README.md").read_text()
    for page in DOCS.glob("*.md"):
        if page.name != "README.md":
            assert f"docs/results/{page.name}" in text, page.name


def test_a_record_can_pivot_and_format_a_table(tmp_path):
    docs = tiny_docs(tmp_path)
    (docs / "data" / "t.csv").write_text(
        "case,engine,err\n1,ours,0.000123\n1,yade,2e-9\n2,ours,0.5\n2,yade,not run\n3,yade,1\n")
    write_record(docs / "data" / "t.yaml", pivot={"index": ["case"], "columns": "engine",
                                                   "values": "err"},
                 formats={"ours": "{:.1e}", "yade": "{:.1e}"})
    (docs / "templates" / "p.md").write_text("{{table: t}}\n")
    text = RP.build(docs, readme=tmp_path / "none.md")[docs / "p.md"]
    assert ("| case | ours | yade |\n|---|---|---|\n| 1 | 1.2e-04 | 2.0e-09 |\n"
            "| 2 | 5.0e-01 | not run |\n| 3 |  | 1.0e+00 |") in text


def test_a_record_can_transpose_a_wide_table(tmp_path):
    docs = tiny_docs(tmp_path)
    (docs / "data" / "t.csv").write_text("engine,h_m,extra,n\nours,0.00731,x,5\nliggghts,0.00728,y,5\n")
    write_record(docs / "data" / "t.yaml", columns=["engine", "h_m", "n"], transpose="engine",
                 formats={"h_m": "{:.4f}"})
    (docs / "templates" / "p.md").write_text("{{table: t}}\n")
    text = RP.build(docs, readme=tmp_path / "none.md")[docs / "p.md"]
    assert "| quantity | ours | liggghts |\n|---|---|---|\n| h_m | 0.0073 | 0.0073 |\n| n | 5 | 5 |" in text


def test_config_readme_lists_every_study_config():
    text = (ROOT / "config" / "README.md").read_text()
    for cfg in sorted((ROOT / "config").glob("*.yaml")):
        if cfg.name != "config.schema.yaml":
            assert f"`{cfg.name}`" in text, f"config/README.md does not list {cfg.name}"


def test_refresh_by_config_takes_every_record_naming_it_and_copies_nothing_when_one_is_missing(tmp_path):
    import yaml
    docs = tiny_docs(tmp_path)
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "x.csv").write_text("name,value,ci\nc,3,\n")
    rec_path = docs / "data" / "t.yaml"
    rec = yaml.safe_load(rec_path.read_text())
    rec["config"] = "config/a.yaml, config/study.yaml"
    rec_path.write_text(yaml.safe_dump(rec, sort_keys=False))
    # a second table of the same config whose source is not made yet
    (docs / "data" / "u.csv").write_text("name,value\nold,1\n")
    (docs / "data" / "u.yaml").write_text(yaml.safe_dump(dict(rec, source="results/y.csv"),
                                                         sort_keys=False))
    assert RP.names_of_config("config/study.yaml", docs=docs) == ["t", "u"]
    assert RP.names_of_config("config/a.yaml", docs=docs) == ["t", "u"]
    with pytest.raises(RP.PageError, match="no record names that config"):
        RP.names_of_config("config/study", docs=docs)
    before = (docs / "data" / "t.csv").read_text()
    with pytest.raises(RP.PageError, match=r"refresh u: results/y.csv is missing"):
        RP.refresh(["t", "u"], docs=docs, root=tmp_path)
    assert (docs / "data" / "t.csv").read_text() == before          # nothing half refreshed
    assert yaml.safe_load(rec_path.read_text())["origin"] == rec["origin"]
    (tmp_path / "results" / "y.csv").write_text("name,value\nnew,2\n")
    assert RP.refresh(RP.names_of_config("config/study.yaml", docs=docs), docs=docs,
                      root=tmp_path, today="2026-02-03") == ["t", "u"]
    assert (docs / "data" / "u.csv").read_text() == "name,value\nnew,2\n"
