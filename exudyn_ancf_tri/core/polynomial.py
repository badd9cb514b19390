"""Exact multivariate polynomials, used to write shape functions once, as printed.

A shape function such as FNMC's ``s1 = xi*(xi**2 + 3*xi*(eta+zeta) - 7*eta*zeta)``
is written as ordinary Python arithmetic on :class:`Polynomial` variables; the
result holds exact coefficients, so derivatives are exact and no formula is
typed twice. Polynomials are evaluated (with derivatives) only when an element
is tabulated at its quadrature points, never in the time loop.
"""
from __future__ import annotations

from collections import defaultdict
from numbers import Number

import numpy as np


class Polynomial:
    """Polynomial in ``nvars`` variables: ``{exponent tuple: coefficient}``."""

    __slots__ = ("nvars", "terms")

    def __init__(self, nvars: int, terms: dict | None = None):
        self.nvars = nvars
        self.terms = {k: float(c) for k, c in (terms or {}).items() if c != 0.0}

    @classmethod
    def variables(cls, nvars: int) -> tuple["Polynomial", ...]:
        """The ``nvars`` coordinate variables x_0 ... x_{n-1}."""
        return tuple(cls(nvars, {tuple(int(i == j) for j in range(nvars)): 1.0})
                     for i in range(nvars))

    def _lift(self, other) -> "Polynomial":
        if isinstance(other, Polynomial):
            if other.nvars != self.nvars:
                raise ValueError("polynomials in different numbers of variables")
            return other
        if isinstance(other, Number):
            return Polynomial(self.nvars, {(0,) * self.nvars: float(other)})
        return NotImplemented

    def __add__(self, other):
        other = self._lift(other)
        if other is NotImplemented:
            return other
        out = defaultdict(float, self.terms)
        for k, c in other.terms.items():
            out[k] += c
        return Polynomial(self.nvars, out)

    __radd__ = __add__

    def __neg__(self):
        return Polynomial(self.nvars, {k: -c for k, c in self.terms.items()})

    def __sub__(self, other):
        return self + (-self._lift(other))

    def __rsub__(self, other):
        return self._lift(other) - self

    def __mul__(self, other):
        other = self._lift(other)
        if other is NotImplemented:
            return other
        out = defaultdict(float)
        for k1, c1 in self.terms.items():
            for k2, c2 in other.terms.items():
                out[tuple(a + b for a, b in zip(k1, k2))] += c1 * c2
        return Polynomial(self.nvars, out)

    __rmul__ = __mul__

    def __truediv__(self, number: float):
        return Polynomial(self.nvars, {k: c / number for k, c in self.terms.items()})

    def __pow__(self, n: int):
        out = self._lift(1.0)
        for _ in range(n):
            out = out * self
        return out

    def derivative(self, var: int) -> "Polynomial":
        """Partial derivative with respect to variable ``var``."""
        out = {}
        for k, c in self.terms.items():
            if k[var] > 0:
                k2 = list(k)
                k2[var] -= 1
                out[tuple(k2)] = c * k[var]
        return Polynomial(self.nvars, out)

    @property
    def degree(self) -> int:
        return max((sum(k) for k in self.terms), default=0)

    def __call__(self, points: np.ndarray) -> np.ndarray:
        """Evaluate at ``points`` of shape (..., nvars); returns shape (...)."""
        points = np.asarray(points, dtype=float)
        out = np.zeros(points.shape[:-1])
        for k, c in self.terms.items():
            term = np.full(points.shape[:-1], c)
            for i, e in enumerate(k):
                if e:
                    term = term * points[..., i] ** e
            out = out + term
        return out

    def __repr__(self):
        return f"Polynomial({self.nvars}, {self.terms})"
