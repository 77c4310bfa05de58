# Submodules reached from outside their top-level module, by path as written in src/:
# `crate::M::child...` (use trees expanded) from a file outside M, child a module file of M.
# Usage: python3 scripts/doors.py src   (a line per submodule with how many paths reach it, then the total)
import os, re, sys
src = sys.argv[1]
def files():
    for d, _, fs in os.walk(src):
        for f in fs:
            if f.endswith('.rs'): yield os.path.join(d, f)
def strip(code):
    code = re.sub(r'//[^\n]*', '', code)
    code = re.sub(r'/\*.*?\*/', '', code, flags=re.S)
    code = re.sub(r'"(\\.|[^"\\])*"', '""', code)
    return code
def expand(tree):
    tree = re.sub(r'\s+', '', tree)
    out = []
    def go(prefix, t):
        if not t: return
        i = t.find('{')
        if i >= 0:
            head = t[:i].rstrip(':'); inner = t[i+1:t.rfind('}')]
            base = prefix + '::' + head if prefix and head else (prefix or head)
            depth = 0; start = 0
            for j, c in enumerate(inner):
                if c == '{': depth += 1
                elif c == '}': depth -= 1
                elif c == ',' and depth == 0:
                    go(base, inner[start:j]); start = j + 1
            go(base, inner[start:])
        else:
            t = t.split('as')[0] if 'as' in t and re.search(r'\bas\b', t) else t
            out.append(prefix + '::' + t if prefix else t)
    go('', tree)
    return out
def ismod(parts):
    p = os.path.join(src, *parts)
    return os.path.isfile(p + '.rs') or os.path.isfile(os.path.join(p, 'mod.rs'))
reached = {}
for f in files():
    rel = os.path.relpath(f, src)
    top = rel.split(os.sep)[0].replace('.rs', '')
    code = strip(open(f).read())
    paths = []
    for m in re.finditer(r'\buse\s+([^;]+);', code):
        paths += expand(m.group(1))
    paths += re.findall(r'\bcrate(?:::\w+)+', code)
    for p in paths:
        seg = p.split('::')
        if seg[0] != 'crate' or len(seg) < 3: continue
        m, child = seg[1], seg[2]
        if m == top or not ismod([m]): continue
        if ismod([m, child]):
            reached.setdefault(f'{m}::{child}', set()).add(rel)
for k in sorted(reached): print(k, len(reached[k]))
print('total', len(reached))
