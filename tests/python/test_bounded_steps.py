"""A doStep whose internal substeps or samples would exceed the layer's bound (10^6 per call)
is refused at once, for every FMU with internal steps: fmiError, a message naming the
parameter that sets the internal step (max_internal_step, sample_period), the step size and
the count, and the instance steps on normally afterwards."""

from __future__ import annotations

import pytest

from conftest import all_fmus, require_fmu
from misuse_matrix import ERROR, Target

def _bounded():
    from fmpy import read_model_description
    out = []
    for p in all_fmus():
        names = {v.name for v in read_model_description(str(p)).modelVariables}
        # A sampled model's internal steps are its samples (the controllers also carry the
        # platform's max_internal_step, for their plant model).
        for n in ("sample_period", "max_internal_step"):
            if n in names:
                out.append((p, n))
                break
    return out


BOUNDED = _bounded()


@pytest.mark.parametrize("fmu,parameter", BOUNDED or [(None, None)],
                         ids=lambda x: f"{x.parent.name}-{x.stem}" if hasattr(x, "stem") else x)
def test_a_step_beyond_the_internal_step_bound_is_refused(fmu, parameter):
    if fmu is None:
        pytest.fail("no FMU with internal steps under target/fmu", pytrace=False)
    t = Target.open(require_fmu(fmu))
    c = t.in_state(2)
    try:
        before = t.serialized(c)
        n = len(t.messages)
        if t.fmi == 2:
            st = t.do_step(c, 0.0, 1e6, 1)
        else:
            import ctypes as C
            outs = [C.c_bool(), C.c_bool(), C.c_bool(), C.c_double()]
            st = t.do_step(c, 0.0, 1e6, True, *[C.byref(o) for o in outs])
        assert st == ERROR
        msg = " ".join(m for s, m in t.messages[n:] if s == ERROR)
        for word in (parameter, "h = 1000000", "internal steps", "1000000 one doStep"):
            assert word in msg, f"'{word}' missing from: {msg}"
        assert t.serialized(c) == before, "the refused step changed the instance"
        assert t.step(c, 0.0) == 0, t.messages[-2:]
    finally:
        t.free_fn(c)
