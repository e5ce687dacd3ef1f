"""The genome layouts of the project's networks (``src/model/ann.rs`` and
``src/model/recurrent.rs``), for optimisers written in Python that work on a compact vector.

A feed-forward genome has 182 real genes: the input → hidden weights (15 rows of 9), the 15
hidden biases, the hidden → output weights (2 rows of 15), the 2 output biases; and 15 bits,
one per hidden neuron (switched on or off). A switched-off neuron's genes change nothing.
"""

from __future__ import annotations

from typing import Sequence

NUM_INPUTS = 9
"""Network inputs: 8 IR sensors, then the RF receiver."""
MAX_HIDDEN = 15
"""Hidden neurons a genome holds."""
NUM_OUTPUTS = 2
"""Outputs: left wheel, right wheel."""
FEEDFORWARD_REALS = MAX_HIDDEN * NUM_INPUTS + MAX_HIDDEN + NUM_OUTPUTS * MAX_HIDDEN + NUM_OUTPUTS
"""Real genes of a feed-forward genome (182)."""


def feedforward_indices(active: Sequence[int]) -> list[int]:
    """The positions, in a feed-forward genome's real genes, of the genes that matter when
    exactly the hidden neurons ``active`` are switched on: their input weights and biases,
    their output weights, and the two output biases (``12 * len(active) + 2`` genes)."""
    active = sorted(set(int(h) for h in active))
    if any(not 0 <= h < MAX_HIDDEN for h in active):
        raise ValueError(f"hidden neurons are 0 to {MAX_HIDDEN - 1}")
    out: list[int] = []
    for h in active:
        out.extend(range(h * NUM_INPUTS, (h + 1) * NUM_INPUTS))
    b_hidden = MAX_HIDDEN * NUM_INPUTS
    out.extend(b_hidden + h for h in active)
    w_out = b_hidden + MAX_HIDDEN
    for k in range(NUM_OUTPUTS):
        out.extend(w_out + k * MAX_HIDDEN + h for h in active)
    b_out = w_out + NUM_OUTPUTS * MAX_HIDDEN
    out.extend(range(b_out, b_out + NUM_OUTPUTS))
    return out


def feedforward_bits(active: Sequence[int]) -> list[bool]:
    """The 15 switch bits with exactly the hidden neurons ``active`` on."""
    on = set(int(h) for h in active)
    return [h in on for h in range(MAX_HIDDEN)]


def expand_feedforward(compact: Sequence[float], active: Sequence[int]) -> list[float]:
    """A full feed-forward genome's real genes from the compact vector of
    :func:`feedforward_indices` (every other gene 0)."""
    idx = feedforward_indices(active)
    if len(compact) != len(idx):
        raise ValueError(f"{len(idx)} genes for {len(set(active))} neurons, got {len(compact)}")
    full = [0.0] * FEEDFORWARD_REALS
    for i, x in zip(idx, compact):
        full[i] = float(x)
    return full
