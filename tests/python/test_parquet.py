"""Parquet results of the Rust master: the same columns and the same bits as its CSV, typed
columns, LZ4-compressed row groups written as the run goes; read back by pyarrow and plotted
like a CSV."""

import subprocess
import zipfile

import numpy as np
import pyarrow.parquet as pq
import pytest
from fmpy import read_model_description

from maglev_cosim.plot import plot_csv
from maglev_cosim.results import compare, read_csv, read_parquet, read_results

from conftest import require_ssp

ROW_GROUP = 1 << 15  # rows per row group of the Rust writer


def run(cosim, system, out, *args):
    r = subprocess.run([str(cosim), "run", str(system), "--output", str(out), "--quiet",
                        "--log", "quiet", *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out


@pytest.fixture(scope="module")
def paper(cosim_exe, tmp_path_factory):
    """The paper's case for 4 s at 1e-4 s (40,001 rows: two row groups), every output, CSV and
    Parquet."""
    d = tmp_path_factory.mktemp("paper")
    ssp = require_ssp("fmi3", "paper_ladrc")
    args = ("--stop-time", "4", "--step", "1e-4")
    with zipfile.ZipFile(ssp) as z:
        (d / "plant.fmu").write_bytes(z.read("resources/StewartPlatform.fmu"))
    return (d / "plant.fmu", run(cosim_exe, ssp, d / "r.csv", *args),
            run(cosim_exe, ssp, d / "r.parquet", *args))


def test_parquet_holds_the_csv_bit_for_bit(paper):
    _, csv, parquet = paper
    a, b = read_csv(csv), read_parquet(parquet)
    assert a.columns == b.columns and a.columns[0] == "time" and len(a.columns) > 60
    assert a.data.shape == b.data.shape == (40001, len(a.columns))
    c = compare(a, b, 0.0)
    assert c.ok and c.bit_identical, c.summary()
    assert np.array_equal(a.data.view(np.int64), b.data.view(np.int64))


def test_parquet_columns_are_typed_as_the_variables(paper):
    plant, _, parquet = paper
    t = pq.read_table(parquet)
    types = {f.name: str(f.type) for f in t.schema}
    assert types["time"] == "double"
    md = read_model_description(str(plant))
    kinds = {v.name: v.type for v in md.modelVariables if v.causality == "output"}
    bools = [n for n, k in kinds.items() if k == "Boolean"]
    assert bools, "the plant has Boolean outputs (legs on their end stops)"
    for n, k in kinds.items():
        assert types[f"plant.{n}"] == {"Boolean": "bool", "Float64": "double"}[k], n
        assert not t.schema.field(f"plant.{n}").nullable
    assert t.column(f"plant.{bools[0]}").to_numpy().dtype == bool


def test_parquet_is_written_in_compressed_row_groups(paper):
    _, csv, parquet = paper
    meta = pq.ParquetFile(parquet).metadata
    assert meta.num_rows == 40001
    assert [meta.row_group(i).num_rows for i in range(meta.num_row_groups)] == [ROW_GROUP, 40001 - ROW_GROUP]
    for i in range(meta.num_row_groups):
        rg = meta.row_group(i)
        for j in range(rg.num_columns):
            assert rg.column(j).compression in ("LZ4", "LZ4_RAW")
    assert parquet.stat().st_size < 0.5 * csv.stat().st_size


def test_read_results_and_plot_take_either_format(paper, tmp_path):
    _, csv, parquet = paper
    assert read_results(parquet).columns == read_results(csv).columns
    from_csv = plot_csv(csv, tmp_path / "csv")
    from_pq = plot_csv(parquet, tmp_path / "pq")
    assert [p.name for p, _ in from_csv] == [p.name for p, _ in from_pq]
    assert len(from_pq) >= 3
    for (_, fa), (_, fb) in zip(from_csv, from_pq):
        la = [ln.get_ydata() for ax in fa.axes for ln in ax.get_lines()]
        lb = [ln.get_ydata() for ax in fb.axes for ln in ax.get_lines()]
        assert len(la) == len(lb) > 0
        assert all(np.array_equal(x, y) for x, y in zip(la, lb))
