#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""uff58_parse.py - an independent reader of UFF datasets 151, 164 and
58/58b, written from the record layout documented in formats/uff.h and
the public UFF dataset 58 description (fixed Fortran columns),
not from ditherlab's writer.  Used by the tests to read back what
ditherlab writes.

    uff58_parse.py FILE EXPECT.json   compare FILE with the expectation
                                      written by a test; exit 1 on mismatch
"""
import json
import math
import struct
import sys


class UffError(Exception):
    pass


def _int(s):
    s = s.strip()
    return int(s) if s else 0


def _float(s):
    return float(s.strip().replace('D', 'E').replace('d', 'e'))


def _axis(line):
    if len(line) > 80:
        raise UffError('axis line longer than 80 columns')
    return {'data_type': _int(line[0:10]), 'length_exp': _int(line[10:15]),
            'force_exp': _int(line[15:20]), 'temp_exp': _int(line[20:25]),
            'label': line[26:46].strip(), 'units': line[47:67].strip()}


def _read_line(buf, pos):
    end = buf.index(b'\n', pos)
    line = buf[pos:end].decode('ascii')
    if len(line) > 80:
        raise UffError('line of %d columns at byte %d' % (len(line), pos))
    return line, end + 1


def _parse58(buf, pos, first):
    binary = first[6:7] == 'b'
    nbytes = 0
    if binary:
        order = _int(first[7:13])
        fpfmt = _int(first[13:19])
        nascii = _int(first[19:31])
        nbytes = _int(first[31:43])
        if order != 1 or fpfmt != 2 or nascii != 11:
            raise UffError('58b header: order %d fp %d lines %d' % (order, fpfmt, nascii))
    ds = {'type': 58, 'binary': binary, 'id': []}
    for _ in range(5):
        line, pos = _read_line(buf, pos)
        ds['id'].append(line.rstrip())
    r6, pos = _read_line(buf, pos)
    ds.update(func_type=_int(r6[0:5]), func_id=_int(r6[5:15]), version=_int(r6[15:20]),
              load_case=_int(r6[20:30]), rsp_entity=r6[31:41].strip(),
              rsp_node=_int(r6[41:51]), rsp_dir=_int(r6[51:55]),
              ref_entity=r6[56:66].strip(), ref_node=_int(r6[66:76]), ref_dir=_int(r6[76:80]))
    r7, pos = _read_line(buf, pos)
    ds.update(ord_type=_int(r7[0:10]), n=_int(r7[10:20]), even=_int(r7[20:30]),
              x_min=_float(r7[30:43]), dx=_float(r7[43:56]), z_value=_float(r7[56:69]))
    for name in ('abscissa', 'ordinate', 'denominator', 'z_axis'):
        line, pos = _read_line(buf, pos)
        ds[name] = _axis(line)
    cplx = ds['ord_type'] in (5, 6)
    if ds['ord_type'] not in (4, 6):
        raise UffError('ordinate type %d not double' % ds['ord_type'])
    per = (2 if cplx else 1) + (0 if ds['even'] else 1)
    nvals = ds['n'] * per
    if binary:
        if nbytes != nvals * 8:
            raise UffError('n_bytes %d, expected %d' % (nbytes, nvals * 8))
        vals = list(struct.unpack('<%dd' % nvals, buf[pos:pos + nbytes]))
        pos += nbytes
        end, pos = _read_line(buf, pos)
        if end != '    -1':
            raise UffError('binary payload not followed directly by "    -1": %r' % end)
    else:
        vals = []
        while True:
            line, pos = _read_line(buf, pos)
            if line == '    -1':
                break
            if not ds['even'] and not cplx:
                widths = [13, 20, 13, 20]
            elif not ds['even']:
                widths = [13, 20, 20]
            else:
                widths = [20, 20, 20, 20]
            c = 0
            for w in widths:
                if c >= len(line):
                    break
                vals.append(_float(line[c:c + w]))
                c += w
        if len(vals) != nvals:
            raise UffError('%d values, expected %d' % (len(vals), nvals))
    if ds['even']:
        ds['x'] = [ds['x_min'] + i * ds['dx'] for i in range(ds['n'])]
        data = vals
    else:
        ds['x'] = vals[0::per]
        data = [v for i, v in enumerate(vals) if i % per != 0]
    if cplx:
        ds['re'], ds['im'] = data[0::2], data[1::2]
    else:
        ds['re'], ds['im'] = data, None
    return ds, pos


def parse(path):
    buf = open(path, 'rb').read()
    pos, out = 0, []
    while pos < len(buf):
        line, pos = _read_line(buf, pos)
        if line.strip() == '':
            continue
        if line != '    -1':
            raise UffError('expected "    -1", got %r' % line)
        first, pos = _read_line(buf, pos)
        kind = _int(first[0:6])
        if kind == 58:
            ds, pos = _parse58(buf, pos, first)
        elif kind in (151, 164):
            lines = []
            while True:
                line, pos = _read_line(buf, pos)
                if line == '    -1':
                    break
                lines.append(line)
            ds = {'type': kind, 'lines': lines}
            if kind == 164:
                ds['units_code'] = _int(lines[0][0:10])
                ds['units'] = lines[0][10:30].strip()
                ds['factors'] = [_float(lines[1][i:i + 25]) for i in (0, 25, 50)]
                ds['temp_offset'] = _float(lines[2][0:25])
            else:
                ds['model_name'] = lines[0].rstrip()
                ds['application'] = lines[2].rstrip()
        else:
            raise UffError('unsupported dataset %d' % kind)
        out.append(ds)
    return out


def _close(a, b, rel):
    return abs(a - b) <= rel * max(abs(b), 1e-300) or a == b


def check(path, expect):
    sets = parse(path)
    kinds = [d['type'] for d in sets]
    if kinds[:2] != [151, 164]:
        raise UffError('file starts with datasets %s, not 151, 164' % kinds[:2])
    if sets[1]['units_code'] != 1 or sets[1]['factors'] != [1.0, 1.0, 1.0]:
        raise UffError('164 is not SI')
    fns = [d for d in sets if d['type'] == 58]
    if len(fns) != len(expect['functions']):
        raise UffError('%d functions, expected %d' % (len(fns), len(expect['functions'])))
    for d, e in zip(fns, expect['functions']):
        rel = 0 if d['binary'] else 1e-11
        for k in ('func_type', 'rsp_node', 'rsp_dir', 'ref_node', 'ref_dir', 'n', 'ord_type', 'even'):
            if k in e and d[k] != e[k]:
                raise UffError('%s = %r, expected %r' % (k, d[k], e[k]))
        for k in ('rsp_entity', 'ref_entity'):
            if k in e and d[k] != e[k]:
                raise UffError('%s = %r, expected %r' % (k, d[k], e[k]))
        for ax in ('abscissa', 'ordinate', 'denominator'):
            if ax in e:
                for k, v in e[ax].items():
                    if d[ax][k] != v:
                        raise UffError('%s %s = %r, expected %r' % (ax, k, d[ax][k], v))
        if 'id1' in e and d['id'][0] != e['id1']:
            raise UffError('id1 %r, expected %r' % (d['id'][0], e['id1']))
        for k in ('re', 'im', 'x'):
            if k not in e:
                continue
            for i, (a, b) in enumerate(zip(d[k], e[k])):
                if not _close(a, b, rel if k != 'x' else 1e-5):
                    raise UffError('%s[%d] = %r, expected %r' % (k, i, a, b))
    return len(fns)


if __name__ == '__main__':
    try:
        n = check(sys.argv[1], json.load(open(sys.argv[2])))
        print('%s: %d functions match' % (sys.argv[1], n))
    except (UffError, ValueError, IndexError, struct.error) as e:
        print('%s: %s' % (sys.argv[1], e))
        sys.exit(1)
