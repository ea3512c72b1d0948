"""Checks a trajectory's XDMF sidecar (engine/io/xdmf.hpp), then opens it with ParaView.

usage: check_xdmf.py TRAJECTORY.xdmf FRAMES PARTICLES
1. The XML parses; one spatial grid per frame, each holding the particles and the box.
2. Every HDF DataItem names a dataset that exists in the file with the declared dimensions and
   number type, and every hyperslab selects inside it, with as many values as its result.
3. The box corners are the frame's sheared cell (from box/edges).
4. ParaView (python3-paraview, paraview.simple, headless) reads it: the time steps, the point count,
   the point arrays, and frame K's points equal the file's positions.
Exits non-zero listing every failure; a missing h5py or ParaView is a failure, not a skip.
"""
import pathlib
import sys
import xml.etree.ElementTree as ElementTree

import h5py
import numpy as np

from checks import check, failures, report


def dims(item):
    return tuple(int(x) for x in item.get("Dimensions").split())


def check_hdf_item(item, directory):
    """The dataset an HDF DataItem names: exists, with the declared shape and type; returns its data."""
    file_name, dataset_name = item.text.strip().split(":", 1)
    path = directory / file_name
    with h5py.File(path, "r") as f:
        if dataset_name not in f:
            failures.append(f"{path}:{dataset_name} does not exist")
            return None
        dataset = f[dataset_name]
        check(dataset.shape == dims(item), f"{dataset_name}: shape {dataset.shape}, declared {dims(item)}")
        kind = {"Float": "f", "Int": "i"}[item.get("NumberType")]
        check(dataset.dtype.kind == kind and dataset.dtype.itemsize == int(item.get("Precision")),
              f"{dataset_name}: {dataset.dtype} declared {item.get('NumberType')} {item.get('Precision')}")
        return dataset[()]


def resolve(item, directory):
    """The values a DataItem stands for (XML, HDF, or a hyperslab of an HDF item)."""
    if item.get("ItemType") == "HyperSlab":
        selection, source = list(item)
        start, stride, count = np.array(selection.text.split(), dtype=int).reshape(3, -1)
        data = check_hdf_item(source, directory)
        if data is None:
            return None
        check(len(start) == data.ndim, f"hyperslab rank {len(start)} for {source.text}")
        check(np.all(start + stride * (count - 1) < data.shape), f"hyperslab {start} {count} outside {data.shape}")
        picked = data[tuple(slice(a, a + s * c, s) for a, s, c in zip(start, stride, count))]
        check(picked.size == np.prod(dims(item)), f"hyperslab gives {picked.size} values, result {dims(item)}")
        return picked.reshape(dims(item))
    if item.get("Format") == "HDF":
        return check_hdf_item(item, directory)
    return np.array(item.text.split(), dtype=float).reshape(dims(item))


def check_document(path, frames, particles):
    directory = path.parent
    root = ElementTree.parse(path).getroot()
    temporal = root.find("Domain/Grid")
    check(temporal.get("CollectionType") == "Temporal", "the top grid is not a temporal collection")
    steps = temporal.findall("Grid")
    check(len(steps) == frames, f"{len(steps)} frame grids for {frames} frames")
    with h5py.File(directory / "trajectory.h5md", "r") as f:
        times = f["particles/all/position/time"][()]
        edges = f["particles/all/box/edges/value"][()]
        positions = f["particles/all/position/value"][()]
        particle_stress = f["observables/particle_stress/value"][()]
    for k, step in enumerate(steps):
        check(float(step.find("Time").get("Value")) == times[k], f"frame {k}: time")
        grids = {g.get("Name"): g for g in step.findall("Grid")}
        check(set(grids) == {"particles", "box"}, f"frame {k}: grids {sorted(grids)}")
        particle_grid = grids["particles"]
        topology = particle_grid.find("Topology")
        check(topology.get("TopologyType") == "Polyvertex" and int(topology.get("NumberOfElements")) == particles,
              f"frame {k}: topology")
        points = resolve(particle_grid.find("Geometry/DataItem"), directory)
        check(points is not None and np.array_equal(points, positions[k]), f"frame {k}: geometry is not frame {k}")
        for attribute in particle_grid.findall("Attribute"):
            values = resolve(attribute.find("DataItem"), directory)
            check(values is not None and values.shape[0] == particles, f"frame {k}: {attribute.get('Name')} shape")
        corners = resolve(grids["box"].find("Geometry/DataItem"), directory)
        lx, ly, lz, tilt = edges[k][0, 0], edges[k][1, 1], edges[k][2, 2], edges[k][1, 0]
        bottom = [[0, 0, 0], [lx, 0, 0], [lx + tilt, ly, 0], [tilt, ly, 0]]
        expected = np.array(bottom + [[x, y, lz] for x, y, _ in bottom])
        check(np.allclose(corners, expected, rtol=0, atol=1e-12), f"frame {k}: box corners {corners} != {expected}")
    names = [a.get("Name") for a in steps[0].find("Grid").findall("Attribute")]
    check(names == ["radius", "species", "velocity", "stress", "q6"], f"attributes {names}")
    return positions, times, particle_stress


def check_with_paraview(path, positions, times, particle_stress):
    try:
        from paraview import servermanager
        from paraview.simple import XDMFReader
        from vtk.numpy_interface import dataset_adapter
        from vtk.util import numpy_support
    except ImportError as error:
        failures.append(f"ParaView is not importable ({error}): run scripts/setup.sh (python3-paraview)")
        return
    reader = XDMFReader(FileNames=[str(path)])
    reader.UpdatePipelineInformation()
    check(np.allclose(reader.TimestepValues, times), f"ParaView time steps {list(reader.TimestepValues)}")
    arrays = set(reader.PointData.keys())
    check({"radius", "species", "velocity", "stress", "q6"} <= arrays, f"ParaView point arrays {sorted(arrays)}")
    for k in (0, len(times) - 1):
        reader.UpdatePipeline(times[k])
        data = servermanager.Fetch(reader)
        blocks = [data.GetBlock(b) for b in range(data.GetNumberOfBlocks())]
        # ParaView names a block after its grid, with the time index appended: "particles[3]".
        meta = [data.GetMetaData(b).Get(data.NAME()).split("[")[0] for b in range(data.GetNumberOfBlocks())]
        check(meta == ["particles", "box"], f"ParaView blocks {meta}")
        particles = dataset_adapter.WrapDataObject(blocks[0])
        check(np.allclose(particles.Points, positions[k]), f"ParaView points of frame {k}")
        # The raw components (dataset_adapter would show 9-component tensors as transposed 3 x 3).
        stress = numpy_support.vtk_to_numpy(blocks[0].GetPointData().GetArray("stress"))
        check(np.allclose(stress, particle_stress[k].reshape(positions.shape[1], 9)), f"ParaView stress of frame {k}")
        check(blocks[1].GetNumberOfCells() == 1 and blocks[1].GetNumberOfPoints() == 8, "ParaView box: 1 cell, 8 points")
    print("ParaView read the sidecar")


def main():
    path, frames, particles = pathlib.Path(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
    positions, times, particle_stress = check_document(path, frames, particles)
    if not failures:
        check_with_paraview(path, positions, times, particle_stress)
    report("check_xdmf")


if __name__ == "__main__":
    main()
