# python3 lead_rows.py DIR...: a Markdown table of BM_RumbaFrameRefreshLead's
# rows in DIR/rows-early<round>.txt (run76.sh, run77.sh): each garment and
# solver's device ms per lead, every round of every DIR, and the mean
# against lead 0's.
import collections, glob, re, sys
val = collections.defaultdict(list)
for d in sys.argv[1:]:
    for f in sorted(glob.glob(d + '/rows-early[0-9].txt')):
        for line in open(f):
            m = re.match(r'BM_RumbaFrameRefreshLead/garment:(\d)/jacobi:(\d)/lead:(\d)\S*_median .*device_ms=([0-9.]+)', line)
            if m:
                val[m.groups()[:3]].append(float(m.group(4)))
garments = {'0': '7K skirt', '1': 'dress', '2': '100K skirt'}
leads = sorted({k[2] for k in val})
print('| garment, solver | ' + ' | '.join('lead ' + l for l in leads) + ' |')
print('|---|' + '---|' * len(leads))
for g in '012':
    for j in '10':
        if (g, j, '0') not in val: continue
        base = sum(val[(g, j, '0')]) / len(val[(g, j, '0')])
        cells = []
        for l in leads:
            v = val.get((g, j, l))
            if not v: cells.append(''); continue
            mean = sum(v) / len(v)
            cells.append(', '.join('%.4g' % x for x in v) + ('' if l == '0' else ' (%+.1f %%)' % (100 * (mean / base - 1))))
        print('| %s, %s | %s |' % (garments[g], 'Jacobi' if j == '1' else 'Gauss-Seidel', ' | '.join(cells)))
