"""Status codes and method numbers shared by the jitted loop and the Python facade.

Plain Python (no numba): the facade of a compiled robot (``ikgen.load(..., compiled=True)``)
reads these without importing numba.
"""
CONVERGED, MAX_ITER, SINGULAR, STALLED, OUT_OF_LIMITS, NONFINITE, TIMEOUT, INVALID = 0, 1, 2, 3, 4, 5, 6, 7
STATUS_NAMES = ("converged", "max_iter", "singular", "stalled", "out_of_limits", "nonfinite", "timeout",
                "invalid_input")
NEWTON, DLS = 0, 1
# iparams[6], the global aids of a DLS solve (bits): start from the start table; move a joint that
# turns a full circle a turn back inside when an iterate passes one of its limits (joint_space.project);
# start from the closed-form answer nearest q0 where the arm has one (runtime/closed_form.py)
AID_START_TABLE, AID_WRAP_TURNS, AID_CLOSED_FORM = 1, 2, 4
