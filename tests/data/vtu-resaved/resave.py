import sys
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter
from vtkmodules.vtkCommonCore import vtkInformation
src, outdir = sys.argv[1], sys.argv[2]
r = vtkXMLUnstructuredGridReader(); r.SetFileName(src); r.Update()
g = r.GetOutput()
# what ParaView adds: a range information key on arrays (the writer emits <InformationKey> children)
from vtkmodules.vtkCommonCore import vtkDataArray
pd = g.GetPointData()
for i in range(pd.GetNumberOfArrays()):
    a = pd.GetArray(i)
    if a is not None and a.GetNumberOfComponents() > 1:
        a.GetRange(-1)  # computes L2 norm range, stored as an information key
pts = g.GetPoints().GetData(); pts.GetRange(-1)
modes = {
 'ascii': dict(mode=0), 'binary-zlib-u64': dict(mode=1, comp='zlib', hdr=64), 'binary-none-u32': dict(mode=1, comp=None, hdr=32),
 'appended-raw-zlib-u64': dict(mode=2, comp='zlib', hdr=64, enc=False), 'appended-raw-none-u32': dict(mode=2, comp=None, hdr=32, enc=False),
 'appended-b64-zlib-u32': dict(mode=2, comp='zlib', hdr=32, enc=True), 'appended-b64-none-u64': dict(mode=2, comp=None, hdr=64, enc=True),
 'appended-raw-lz4': dict(mode=2, comp='lz4', hdr=64, enc=False),
}
for name, m in modes.items():
    w = vtkXMLUnstructuredGridWriter(); w.SetInputData(g); w.SetFileName('%s/%s.vtu' % (outdir, name))
    w.SetDataMode(m['mode'])
    if m.get('hdr') == 32: w.SetHeaderTypeToUInt32()
    elif m.get('hdr') == 64: w.SetHeaderTypeToUInt64()
    c = m.get('comp')
    if c == 'zlib': w.SetCompressorTypeToZLib()
    elif c == 'lz4': w.SetCompressorTypeToLZ4()
    else: w.SetCompressorTypeToNone()
    if 'enc' in m: w.SetEncodeAppendedData(m['enc'])
    w.Write()
print('ok')
