"""Reads granlift's ParaView files back with VTK (python3-vtk9), a second
reader: prints one JSON object per file given, with what the tests check.
Exit 3 when the vtk module is missing (the test then skips)."""
import json
import sys
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLPolyDataReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
except ImportError:
    sys.exit(3)


def arrays(data):
    out = {}
    for name, part in (("point", data.GetPointData()), ("cell", data.GetCellData())):
        for k in range(part.GetNumberOfArrays()):
            a = part.GetArray(k)
            v = vtk_to_numpy(a)
            out[name + ":" + a.GetName()] = {"components": a.GetNumberOfComponents(),
                                             "tuples": a.GetNumberOfTuples(),
                                             "min": float(v.min()) if v.size else None,
                                             "max": float(v.max()) if v.size else None}
    return out


def field(data):
    f = data.GetFieldData()
    out = {}
    for k in range(f.GetNumberOfArrays()):
        a = f.GetAbstractArray(k)
        if a.GetName() == "provenance":
            out["provenance"] = json.loads(a.GetValue(0))
        elif a.GetName() == "TimeValue":
            out["time"] = a.GetTuple1(0)
    return out


def read(path):
    if path.endswith(".pvd"):
        root = ET.parse(path).getroot()
        return {"datasets": [dict(d.attrib) for d in root.iter("DataSet")]}
    r = vtkXMLImageDataReader() if path.endswith(".vti") else vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    if r.GetErrorCode() != 0:
        raise SystemExit("vtk could not read %s" % path)
    d = r.GetOutput()
    out = {"points": d.GetNumberOfPoints(), "cells": d.GetNumberOfCells(), "arrays": arrays(d)}
    out.update(field(d))
    if path.endswith(".vti"):
        out["dimensions"] = list(d.GetDimensions())
    else:
        out["lines"] = d.GetNumberOfLines()
        out["polys"] = d.GetNumberOfPolys()
    return out


if __name__ == "__main__":
    print(json.dumps({p: read(p) for p in sys.argv[1:]}))
