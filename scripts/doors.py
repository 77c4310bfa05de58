# Submodules reached from outside their top-level module, by path as written in src/:
# `crate::M::child::...` (use trees expanded) from a file outside M, child a module file of M,
# or `crate::M::child` itself while M/mod.rs declares the child `pub` (a path ending at a
# private child names the item M re-exports under that name, as `crate::io::decode`).
# The API children of tests/it/tidy.rs (`API_CHILDREN`, each with its reason) are listed
# apart and not counted; the target is a total of 0, which the tidy test enforces.
# Usage: python3 scripts/doors.py src   (a line per submodule with how many files reach it, then the total)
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
def declared_public(m, child):
    p = os.path.join(src, m, 'mod.rs')
    text = open(p).read() if os.path.isfile(p) else ''
    return any(l.strip().startswith('pub') and l.strip().endswith(f' mod {child};') for l in text.splitlines())
tidy = os.path.join(os.path.dirname(os.path.abspath(src)), 'tests', 'it', 'tidy.rs')
api = set()
if os.path.isfile(tidy):
    block = open(tidy).read().split('const API_CHILDREN', 1)[-1].split('];', 1)[0]
    api = {f'{a}::{b}' for a, b in re.findall(r'\(\s*"(\w+)",\s*"(\w+)"', block)}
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
        if ismod([m, child]) and (len(seg) > 3 or declared_public(m, child)):
            reached.setdefault(f'{m}::{child}', set()).add(rel)
for k in sorted(reached): print(k, len(reached[k]), '(API child)' if k in api else '')
print('total', sum(1 for k in reached if k not in api))
