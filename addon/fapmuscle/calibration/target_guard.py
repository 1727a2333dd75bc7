"""No target made worse: the constants a fit proposes are taken only as far, along the way from
the constants it started from, as every target agrees, so that no target's error grows.

A least-squares fit lowers the total and may trade one target for the rest: on ICT's dev shapes
it took the open jaw from 0.253 to 0.300, and the brows driven by their coded FAPs from 0.56 to
0.61, to help the lips' shapes. A change every target agrees with is the one to expect to carry
to shapes the fit never saw."""

SHARES = (1.0, 0.5, 0.25)  # of the proposed change, tried in turn; none agreed: no change


def agreed(model, params, proposed, accept):
    """Generator returning (regions, rig, share, accepted) for the largest share of the change
    from params' base to `proposed` (a vector of `params`) that `accept(rig)` (a generator)
    accepts, with what it returned; (base, None, 0.0, None) when it accepts none."""
    start = params.vector()
    for share in SHARES:
        regions = params.regions(start + share * (proposed - start))
        rig = model.build(regions)
        yield
        accepted = yield from accept(rig)
        if accepted is not None:
            return regions, rig, share, accepted
    return params.base, None, 0.0, None
