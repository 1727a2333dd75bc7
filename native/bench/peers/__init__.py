"""Peers of the core's rig frame, for the benchmark only (not shipped in the add-on): the same
muscle targets and skin solve in expert numpy (numpy_peer) and with scipy.sparse factored once
(scipy_peer), on the shared ground of problem.FrameProblem; compare.run times the three."""
