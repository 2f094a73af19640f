"""A deliberately plain, object-per-node Python model of CQI, written from the rules in
``cqi_learning.trees.cqi``'s docstring, used to cross-check the flat-array numba implementation."""
from __future__ import annotations

import numpy as np


class Cand:
    def __init__(self, m, u, q, n_a):
        self.m, self.u = m, u
        self.q = [np.array(q, float), np.array(q, float)]
        self.v = [0.5, 0.5]


class Node:
    def __init__(self, q, v, low, high, n_s):
        self.q = np.array(q, float)
        self.v = v
        self.low = np.array(low, float)
        self.high = np.array(high, float)
        self.feature = None
        self.u = None
        self.left = self.right = None
        self.cands = [
            Cand(m, p / n_s * (self.high[m] - self.low[m]) + self.low[m], q, len(q))
            for m in range(len(low))
            for p in range(1, n_s)
        ]

    def leaf(self, s):
        n = self
        while n.feature is not None:
            n = n.left if s[n.feature] < n.u else n.right
        return n


class RefCQI:
    def __init__(self, low, high, n_a, alpha, gamma, d, hmax, hdecay, n_s):
        self.root = Node(np.zeros(n_a), 1.0, low, high, n_s)
        self.alpha, self.gamma, self.d = alpha, gamma, d
        self.hmax, self.hdecay, self.h, self.n_s = hmax, hdecay, hmax, n_s

    def eu(self, c, a_star):
        return sum((c.q[i].max() - c.q[i][a_star]) * c.v[i] for i in range(2))

    def update(self, s, a, r, s2, done):
        target = r if done else r + self.gamma * self.root.leaf(s2).q.max()
        d, al = self.d, self.alpha
        n = self.root
        prod = 1.0
        while True:
            n.v = n.v * d + (1 - d)
            prod *= n.v
            if n.feature is None:
                break
            c, o = (n.left, n.right) if s[n.feature] < n.u else (n.right, n.left)
            o.v *= d
            n = c
        n.q[a] = (1 - al) * n.q[a] + al * target
        for c in n.cands:
            side = 0 if s[c.m] < c.u else 1
            c.v = [c.v[0] * d, c.v[1] * d]
            c.v[side] += 1 - d
            c.q[side][a] = (1 - al) * c.q[side][a] + al * target
        a_star = int(np.argmax(n.q))
        eus = [self.eu(c, a_star) for c in n.cands]
        k = int(np.argmax(eus))
        if prod * eus[k] > self.h:
            c = n.cands[k]
            n.feature, n.u = c.m, c.u
            lh = n.high.copy()
            lh[c.m] = c.u
            rl = n.low.copy()
            rl[c.m] = c.u
            n.left = Node(c.q[0], c.v[0], n.low, lh, self.n_s)
            n.right = Node(c.q[1], c.v[1], rl, n.high, self.n_s)
            n.cands = []
            self.h = self.hmax
            return True
        self.h *= self.hdecay
        return False

    def size(self, n=None):
        n = n or self.root
        return 1 if n.feature is None else 1 + self.size(n.left) + self.size(n.right)
