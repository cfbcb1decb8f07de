"""Batch triangulation on Dask, on a real local cluster of two worker processes."""

from __future__ import annotations

import pickle
from collections.abc import Iterator

import numpy as np
import pytest

pytest.importorskip("dask")
distributed = pytest.importorskip("distributed")
pd = pytest.importorskip("pandas")

import dask.array as da  # noqa: E402
import dask.bag as db  # noqa: E402
import dask.dataframe as dd  # noqa: E402

import pydelaunay as pdl  # noqa: E402
import pydelaunay.dask as pdask  # noqa: E402
from conftest import assert_same_triangulation  # noqa: E402


@pytest.fixture(scope="module")
def client() -> Iterator[distributed.Client]:
    cluster = distributed.LocalCluster(
        n_workers=2,
        processes=True,
        threads_per_worker=1,
        host="127.0.0.1",
        dashboard_address=None,
    )
    with cluster, distributed.Client(cluster) as c:
        yield c


def point_sets(count: int, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.random((int(n), 2)) for n in rng.integers(0, 40, size=count)]


def test_bag_matches_single_triangulations(client: distributed.Client) -> None:
    sets = point_sets(300)
    bag = pdask.triangulate_bag(db.from_sequence(sets, npartitions=6))
    batches = bag.compute()
    assert len(batches) == 6 and all(isinstance(b, pdl.DelaunayBatch) for b in batches)
    res = pdask.compute_batch(bag)
    assert len(res) == len(sets)
    for k, points in enumerate(sets):
        assert_same_triangulation(res[k], pdl.Delaunay(points))
    # Both worker processes took part.
    assert len(client.scheduler_info()["workers"]) == 2


def test_bag_errors_are_collected_per_partition(client: distributed.Client) -> None:
    sets: list[object] = list(point_sets(20, seed=1))
    sets[13] = [[0.0, float("nan")]]
    bag = pdask.triangulate_bag(db.from_sequence(sets, npartitions=2), errors="collect")
    res = pdask.compute_batch(bag)
    assert list(res.errors) == [13]
    assert (
        res.errors[13] == "sets[3] has a non-finite coordinate (nan) at row 0"
    )  # within its partition
    with pytest.raises(ValueError, match=r"sets\[3\] has a non-finite coordinate"):
        pdask.triangulate_bag(db.from_sequence(sets, npartitions=2)).compute()


def test_array_of_equal_sets(client: distributed.Client) -> None:
    rng = np.random.default_rng(2)
    points = rng.random((400, 25, 2))
    arr = da.from_array(points, chunks=(100, 5, 2))  # chunks across sets are joined first
    bag = pdask.triangulate_array(arr)
    assert bag.npartitions == 4
    res = pdask.compute_batch(bag)
    for k in (0, 99, 100, 399):
        assert_same_triangulation(res[k], pdl.Delaunay(points[k]))
    with pytest.raises(ValueError, match=r"array must have shape \(s, n, 2\), got shape \(4, 3\)"):
        pdask.triangulate_array(da.zeros((4, 3)))


def test_dataframe_grouped_by_set_id(client: distributed.Client) -> None:
    sets = [s for s in point_sets(60, seed=3) if len(s)]  # a set without points has no rows
    ids = np.repeat(np.arange(len(sets)) * 7, [len(s) for s in sets])
    frame = pd.DataFrame(
        {"cell": ids, "x": np.concatenate(sets)[:, 0], "y": np.concatenate(sets)[:, 1]}
    )
    # shuffled rows: each set's points keep their relative order, which the result refers to
    frame = frame.sample(frac=1.0, random_state=0).sort_values("cell", kind="stable")
    ddf = dd.from_pandas(frame.set_index("cell"), npartitions=4, sort=True)
    out = pdask.triangulate_dataframe(ddf, "cell").compute()
    assert list(out.columns) == ["cell", *pdask.SIMPLEX_COLUMNS]
    rows_in_partitions = ddf.compute()  # the points in the order the partitions hold them
    for k in range(len(sets)):
        points = rows_in_partitions.loc[[7 * k], ["x", "y"]].to_numpy()
        alone = pdl.Delaunay(points)
        assert sorted(map(tuple, points.tolist())) == sorted(map(tuple, sets[k].tolist()))
        rows = out[out["cell"] == 7 * k]
        np.testing.assert_array_equal(rows[["v0", "v1", "v2"]].to_numpy(), alone.simplices)
        np.testing.assert_array_equal(rows[["n0", "n1", "n2"]].to_numpy(), alone.neighbors)


def test_dataframe_with_the_set_id_as_a_column(client: distributed.Client) -> None:
    frame = pd.DataFrame(
        {
            "id": ["b", "a", "b", "a", "b", "a", "b"],
            "px": [0, 5, 1, 6, 0, 5, 1.0],
            "py": [0, 5, 0, 5, 1, 6, 1.0],
        }
    )
    out = pdask.triangulate_dataframe(dd.from_pandas(frame, npartitions=1), "id", x="px", y="py")
    got = out.compute()
    assert got["id"].tolist() == ["a", "b", "b"]
    square = pdl.Delaunay(frame[frame["id"] == "b"][["px", "py"]].to_numpy())
    np.testing.assert_array_equal(
        got[got["id"] == "b"][["v0", "v1", "v2"]].to_numpy(), square.simplices
    )


def test_batches_travel_between_processes_compactly(client: distributed.Client) -> None:
    sets = point_sets(200, seed=4)
    res = pdl.triangulate_many(sets)
    # a batch made in a worker process arrives whole, and one sent there comes back equal
    remote = client.submit(pdl.triangulate_many, sets).result()
    back = client.submit(lambda b: b, res).result()
    for other in (remote, back):
        for name in pdl.DelaunayBatch._arrays:
            np.testing.assert_array_equal(getattr(other, name), getattr(res, name), err_msg=name)
    member = client.submit(lambda b: b[5], res).result()
    assert_same_triangulation(member, pdl.Delaunay(sets[5]))
    assert len(pickle.dumps(res)) < 2 * sum(
        getattr(res, n).nbytes for n in pdl.DelaunayBatch._arrays
    )
