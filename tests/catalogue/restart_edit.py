#!/usr/bin/env python3
"""Edit one value of a trisurf restart file and write valid CRCs (docs/restart-format.md), so that the
reader's range checks, not its CRC check, are what a catalogue case meets.
  restart_edit.py FILE PARM NAME VALUE      a record of PARM (or META, VSTA, CNTR): kind i, u or d
  restart_edit.py FILE VPRP ARRAY VERTEX VALUE  ARRAY one of c0 w f kappa kappa2 adhesion
The file is rewritten in place."""
import struct
import sys
import zlib


def sections(b):
    off = 20
    while off + 16 <= len(b):
        tag = bytes(b[off:off + 4]).decode()
        n = struct.unpack_from('<Q', b, off + 4)[0]
        yield tag, off, n
        off += 16 + n


def fix_crc(b, off, n):
    struct.pack_into('<I', b, off + 12 + n, zlib.crc32(bytes(b[off:off + 12 + n])) & 0xffffffff)


def main():
    path, sec = sys.argv[1], sys.argv[2]
    b = bytearray(open(path, 'rb').read())
    for tag, off, n in sections(b):
        if tag != sec:
            continue
        p = off + 12
        if sec == 'VPRP':
            arrays = ['c0', 'w', 'f', 'kappa', 'kappa2', 'adhesion']
            name, vertex, value = sys.argv[3], int(sys.argv[4]), float(sys.argv[5])
            nv = (n) // (2 + 48 + 24)
            struct.pack_into('<d', b, p + 2 * nv + 8 * nv * arrays.index(name) + 8 * vertex, value)
        else:
            name, value = sys.argv[3].encode(), sys.argv[4]
            q, end = p, p + n
            while q < end:
                ln = b[q]
                nm = bytes(b[q + 1:q + 1 + ln])
                kind = chr(b[q + 1 + ln])
                v = q + 2 + ln
                size = 8 if kind in 'iud' else 4 + struct.unpack_from('<I', b, v)[0]
                if nm == name:
                    fmt = {'i': '<q', 'u': '<Q', 'd': '<d'}[kind]
                    struct.pack_into(fmt, b, v, float(value) if kind == 'd' else int(value))
                    break
                q = v + size
            else:
                sys.exit('no record %s in %s' % (sys.argv[3], sec))
        fix_crc(b, off, n)
        open(path, 'wb').write(b)
        return
    sys.exit('no section ' + sec)


main()
