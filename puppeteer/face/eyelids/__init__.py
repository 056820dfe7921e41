"""Eyelids and Orbicularis Oculi (paper 3.3): the lid closing, the levator, the squeeze, blinks.

``stage.EyelidStage`` is the solver stage; ``coupling`` the paper's closing/squeezing rule;
``geometry`` the per-eye lid data (margins, hinge coordinates, fall-off) computed once from the
mesh; ``pose`` the lid pose as a function of the levels; ``sphincter`` Waters' sphincter muscle.
"""
