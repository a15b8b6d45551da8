import collections, statistics, sys
d=collections.defaultdict(dict); bins=[]
for l in open(sys.argv[1]):
    if l.startswith('#'): continue
    r,b,k,v=l.split(); d[(b,k)][int(r)]=float(v)
    if b not in bins: bins.append(b)
base=bins[0]
for k in sorted(set(k for _,k in d)):
    a=d[(base,k)]
    line=f'{k:28s} {base} {statistics.median(a.values()):.2f}'
    for b in bins[1:]:
        c=d[(b,k)]; ratios=[c[r]/a[r] for r in a if r in c]
        line+=f' | {b} {statistics.median(c.values()):.2f} ratio {statistics.median(ratios):.3f} ({min(ratios):.2f}-{max(ratios):.2f})'
    print(line)
