"""Shared foundation of both carriage models.

Vehicle parameters (:mod:`carriage.parameters`), free-free beam modes (:mod:`carriage.beam`),
the linear-model object both models produce (:mod:`carriage.linear`), and the analyses that
take any such object: modes (:mod:`carriage.modes`), frequency response (:mod:`carriage.frf`).
"""
