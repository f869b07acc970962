# python3 rows.py DIR A B ...: a Markdown table of the bench rows that
# bench_rows.sh's `bench` wrote to DIR/rows-NAME<round>.txt. One line a
# row: each build's median per round (device ms, or garment-frames a second
# for the batch: device_mean_pairs_per_s, over whole rebuild cycles), and
# each later build's mean over rounds against A's.
import re,sys,glob,collections,os
d=sys.argv[1]; builds=sys.argv[2:]
val=collections.defaultdict(lambda: collections.defaultdict(list))
for b in builds:
    for f in sorted(glob.glob('%s/rows-%s[0-9].txt'%(d,b))):
        for line in open(f):
            if '_median' not in line: continue
            name=line.split()[0].replace('/min_time:0.300/manual_time_median','').replace('/iterations:20/manual_time_median','').replace('/median','')
            m=re.search(r'device_mean_pairs_per_s=([0-9.]+)k',line)
            if m: v=float(m.group(1))*1000; key=name+' pairs/s'
            else:
                m=re.search(r'device_ms=([0-9.]+)',line); v=float(m.group(1)); key=name+' ms'
            val[key][b].append(v)
print('| row | '+' | '.join(builds)+' | '+' | '.join('%s / %s'%(b,builds[0]) for b in builds[1:])+' |')
print('|'+'---|'*(1+2*len(builds)-1))
for k in val:
    means={b:sum(val[k][b])/len(val[k][b]) for b in builds if val[k][b]}
    if builds[0] not in means: continue  # a row only later builds have (run 76's leads)
    cells=[', '.join(('{:,.0f}'.format(x) if x > 1000 else '%.4g'%x) for x in val[k][b]) for b in builds]
    rat=['%+.1f %%'%(100*(means[b]/means[builds[0]]-1)) if b in means else '' for b in builds[1:]]
    print('| %s | %s | %s |'%(k.replace('BM_',''),' | '.join(cells),' | '.join(rat)))
