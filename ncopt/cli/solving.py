"""ncopt solve and ncopt certify: every solution for the problem's load, and the
uniqueness criterion that applies (principal minors, or physical) with its proof."""

from __future__ import annotations

import argparse

from ._options import (
    add_scene_arguments,
    add_time_limit,
    contact_labels,
    header,
    load_target,
    print_json,
    remaining_time,
    vector_text,
)

__all__ = ["solve_arguments", "solve_command", "certify_arguments", "certify_command"]


# -- ncopt solve -------------------------------------------------------------------------
def solve_arguments(p: argparse.ArgumentParser) -> None:
    from ..solvers import SOLVERS

    add_scene_arguments(p)
    p.add_argument("--method", "-m", default="auto", choices=["auto", *sorted(SOLVERS)],
                   help="solution method (default: auto, a complete method chosen by the "
                        "problem's structure and size)")
    add_time_limit(p, "stop the method after this long (the list may then be partial)")


def solve_command(args) -> int:
    from ..solvers import solve

    view, meta = load_target(args)
    sols = solve(view, method=args.method, time_limit=remaining_time(args))
    if args.json:
        return print_json(meta, sols.as_dict())
    labels = contact_labels(view)
    print(header(meta))
    head, *pieces = sols.summary(pieces=True).splitlines()
    print(head)
    if "auto" in sols.info:
        print(f"method {sols.method} chosen by auto: {sols.info['auto']}")
    for line in pieces:
        print(line)
    if sols.pieces and sols.info.get("pieces", {}).get("closed"):
        # a continuum: the pieces above say what varies; the solutions lie on them
        print(f"the method's {len(sols.solutions)} solution(s) lie on these pieces "
              "(--json lists each)")
        return 0
    for i, s in enumerate(sols.solutions, 1):
        print(f"solution {i}: {s.summary(labels)}")
        for title, key in (("accelerations", "accelerations"),
                           ("gap accelerations", "gap_accelerations")):
            v = getattr(s, key)
            if v is not None and len(v):
                print(f"  {title:18s} {vector_text(v, labels.get(key))}")
        for contact, d in (getattr(s, "slip_directions", None) or {}).items():
            print(f"  {'slip direction':18s} {contact} = ({', '.join(f'{x:.6g}' for x in d)})")
    if sols.solutions:
        print(f"worst residual {sols.residual:.2e}")
    return 0


# -- ncopt certify -----------------------------------------------------------------------
def certify_arguments(p: argparse.ArgumentParser) -> None:
    add_scene_arguments(p)
    p.add_argument("--method", "-m", default="auto",
                   choices=["auto", "exhaustive", "symmetric_pd", "diagonal_lmi"],
                   help="how to decide (default auto: small minors, M + M^T, then the "
                        "exhaustive test or the diagonal LMI)")
    p.add_argument("--max-exhaustive-k", type=int, default=28, metavar="K",
                   help="largest k for the exhaustive O(2^k) test under --method auto "
                        "(default 28)")
    add_time_limit(p, "stop the exhaustive test after this long (verdict: undecided)")
    p.add_argument("--no-verify", action="store_true",
                   help="skip the independent exact re-check of the certificate")


def certify_command(args) -> int:
    from ..analysis.certificates import Witness, certify

    view, meta = load_target(args)
    cert = certify(view, method=args.method, max_exhaustive_k=args.max_exhaustive_k,
                   time_limit=remaining_time(args))
    # the re-check costs about what the test did: within what is left of the limit
    verified = None if args.no_verify else cert.verify(time_limit=remaining_time(args))
    if args.json:
        print_json(meta, {**cert.as_dict(), "verified": verified})
        return 0 if verified is not False else 1
    from ..studies.report import criterion_title

    print(header(meta))
    print(f"{criterion_title(cert.criterion)}: {cert.summary()}")
    if cert.is_p is False:
        loads = "applied forces" if cert.criterion.value == "physical" else "loads"
        print(f"NOT uniquely solvable: for some {loads} there are several solutions or none")
    print(f"  method {cert.method.value}: {cert.reason}")
    w = cert.witness
    if w is not None:
        print(f"  witness: {w.summary()}")
    if isinstance(w, Witness) and not w.physical:  # a principal-minor witness: its vectors
        names = [view.label(i) for i in range(cert.k)]
        what = "M" if view.kind == "lcp" else "A*"
        if w.index_set:
            print(f"  sign-reversing x   {vector_text(w.vector, names)}   "
                  f"(x_i ({what} x)_i <= 0)")
        else:
            print(f"  null vector of A1  {vector_text(w.vector, names)}")
        if w.load is not None:
            print(f"  witness load q     {vector_text(w.load, names)}")
        if w.rhs is not None:
            print(f"  right-hand side B  {vector_text(w.rhs, names)}   (A1 x - A2 y = B)")
        if not w.load_is_exact:
            print("  (the printed floats round the exact rational load, which --json gives)")
    if w is not None:
        for i, s in enumerate(w.solved if w.physical else w.solutions, 1):
            print(f"  solution {i}: {s.summary()}")
    if verified is not None:
        print(f"verified independently in exact arithmetic: {'yes' if verified else 'NO'}")
    elif not args.no_verify:
        print("verified independently in exact arithmetic: not finished within the time "
              "limit (run without --time-limit to re-check)")
    return 0 if verified is not False else 1
