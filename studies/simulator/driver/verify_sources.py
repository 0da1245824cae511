# Own code: checks the hand-reconstructed simulator files against MANIFEST.tsv (char counts + hash).
import sys, os, hashlib
root = sys.argv[1]; ok = True
for line in open(os.path.join(os.path.dirname(__file__), 'MANIFEST.tsv')).read().splitlines()[1:]:
    repo, commit, path, n, h = line.split('\t')
    p = os.path.join(root, path)
    if not os.path.exists(p): print('MISSING', path); ok = False; continue
    s = open(p, encoding='utf-8').read()
    hh = hashlib.sha256(s.encode('utf-8')).hexdigest()[:16]
    if len(s) != int(n) or hh != h: print('MISMATCH', path, len(s), n, hh, h); ok = False
print('all sources verified' if ok else 'SOURCE PROBLEMS'); sys.exit(0 if ok else 1)
