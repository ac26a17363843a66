import sys
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter
r = vtkXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.Update()
g = r.GetOutput()
pd = g.GetPointData()
while pd.GetNumberOfArrays(): pd.RemoveArray(0)
cd = g.GetCellData()
while cd.GetNumberOfArrays(): cd.RemoveArray(0)
g.GetFieldData().Initialize()
w = vtkXMLUnstructuredGridWriter(); w.SetInputData(g); w.SetFileName(sys.argv[2]); w.SetDataMode(1); w.Write()
