#!/usr/bin/env python3
"""How far apart in memory the neighbours of a bed sit after sorting along a Morton or a
Hilbert curve of the cells (docs/performance.md#spatial-sort).

    /usr/bin/python3 bench/curve_locality.py NX NY NZ     # e.g. 203 203 25: the 1e6 slab

Particles on a jittered cubic lattice one diameter apart (5.9 mm, the core benchmark's
sizes), cells of the neighbour cutoff (7.7 mm), sorted by the cell's curve index (ties in
random order, as by id). For each lattice-neighbour pair it prints the share whose slots
are more than T apart: a pair read from beyond the caches costs a trip to memory.
The Hilbert index is Skilling's transform ("Programming the Hilbert curve", 2004).
"""
import sys

import numpy as np

rng=np.random.default_rng(1)
d=5.9e-3; cut=7.7e-3
nx,ny,nz=[int(s) for s in sys.argv[1:4]]
I,J,K=np.meshgrid(np.arange(nx),np.arange(ny),np.arange(nz),indexing='ij')
P=np.stack([I.ravel(),J.ravel(),K.ravel()],1).astype(float)*d + rng.uniform(-0.1*d,0.1*d,(I.size,3))
n=len(P); print("n",n)
C=np.floor(P/cut).astype(np.int64)
def spread(v):
    v=v.astype(np.uint64)&np.uint64(0x1fffff)
    for s,m in [(32,0x1f00000000ffff),(16,0x1f0000ff0000ff),(8,0x100f00f00f00f00f),(4,0x10c30c30c30c30c3),(2,0x1249249249249249)]:
        v=(v|(v<<np.uint64(s)))&np.uint64(m)
    return v
morton=spread(C[:,0])|(spread(C[:,1])<<np.uint64(1))|(spread(C[:,2])<<np.uint64(2))
def hilbert(X, bits):
    """Hilbert index of integer cell coordinates X (n x 3), each below 2**bits."""
    X = X.copy().astype(np.int64)
    nd = 3
    # inverse undo of the excess work (Skilling's AxestoTranspose)
    Q = 1 << (bits - 1)
    while Q > 1:
        P = Q - 1
        for i in range(nd):
            hit = (X[:, i] & Q) != 0
            X[hit, 0] ^= P                      # invert the low bits of axis 0
            t = (X[~hit, 0] ^ X[~hit, i]) & P   # or exchange the low bits of axes 0 and i
            X[~hit, 0] ^= t
            if i != 0:
                X[~hit, i] ^= t
        Q >>= 1
    # Gray encode
    for i in range(1, nd):
        X[:, i] ^= X[:, i - 1]
    t = np.zeros(len(X), np.int64)
    Q = 1 << (bits - 1)
    while Q > 1:
        t[(X[:, nd - 1] & Q) != 0] ^= Q - 1
        Q >>= 1
    for i in range(nd):
        X[:, i] ^= t
    # the transposed index, bit b of axis i, to one integer
    h = np.zeros(len(X), np.uint64)
    for b in range(bits):
        for i in range(nd):
            h |= ((X[:, i] >> b) & 1).astype(np.uint64) << np.uint64(b * nd + (nd - 1 - i))
    return h


# the index is a Hilbert curve: along it, consecutive cells of a 16^3 cube are face neighbours
_g = np.stack(np.meshgrid(*[np.arange(16)] * 3, indexing="ij"), -1).reshape(-1, 3)
assert np.abs(np.diff(_g[np.argsort(hilbert(_g, 4))], axis=0)).sum(1).max() == 1
bits=int(np.ceil(np.log2(C.max()+1)))
hil=hilbert(C,bits)
ids=np.arange(n)
lin=lambda i,j,k:(i*ny+j)*nz+k
offs=[(a,b,c) for a in (-1,0,1) for b in (-1,0,1) for c in (-1,0,1) if (a,b,c)>(0,0,0)]
for name,key in [("morton",morton),("hilbert",hil)]:
    order=np.lexsort((rng.permutation(n),key))
    pos=np.empty(n,np.int64); pos[order]=np.arange(n)
    dist=[]
    for a,b,c in offs:
        i0=I.ravel();j0=J.ravel();k0=K.ravel()
        m=(i0+a>=0)&(i0+a<nx)&(j0+b>=0)&(j0+b<ny)&(k0+c>=0)&(k0+c<nz)
        p=lin(i0[m],j0[m],k0[m]); q=lin(i0[m]+a,j0[m]+b,k0[m]+c)
        dist.append(np.abs(pos[p]-pos[q]))
    dist=np.concatenate(dist)
    print(name, " ".join("%.3f(>%d)"%((dist>t).mean(),t) for t in (1024,4096,16384,65536,262144)))
