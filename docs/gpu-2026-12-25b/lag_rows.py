# python3 lag_rows.py DIR: a Markdown table of BM_RumbaFrameFirstQueryLag's
# rows in DIR/rows-lag<round>.txt (run78.sh): each garment and solver's
# device ms per (refresh lead, first-query lag), both rounds, and the mean
# against lead 0, lag 0 of the same rounds.
import collections, glob, re, sys
val = collections.defaultdict(list)
for f in sorted(glob.glob(sys.argv[1] + '/rows-lag[0-9].txt')):
    for line in open(f):
        m = re.match(r'BM_RumbaFrameFirstQueryLag/garment:(\d)/jacobi:(\d)/lead:(\d)/lag:(\d)\S*_median .*device_ms=([0-9.]+)',
                     line)
        if m:
            val[m.groups()[:4]].append(float(m.group(5)))
garments = {'0': '7K skirt', '1': 'dress', '2': '100K skirt'}
cols = sorted({k[2:] for k in val})
print('| garment, solver | ' + ' | '.join('lead %s, lag %s' % c for c in cols) + ' |')
print('|---|' + '---|' * len(cols))
for g in '012':
    for j in '10':
        if (g, j, '0', '0') not in val: continue
        base = sum(val[(g, j, '0', '0')]) / len(val[(g, j, '0', '0')])
        cells = []
        for c in cols:
            v = val.get((g, j) + c)
            if not v: cells.append(''); continue
            mean = sum(v) / len(v)
            cells.append('%.4f' % mean + ('' if c == ('0', '0') else ' (%+.1f %%)' % (100 * (mean / base - 1))))
        print('| %s, %s | %s |' % (garments[g], 'Jacobi' if j == '1' else 'Gauss-Seidel', ' | '.join(cells)))
