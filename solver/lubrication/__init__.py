"""Lubrication kernels: the Reynolds equation, its cavitation and its integrals.

The model: docs/model.md §Mixed lubrication, §Journal bearings and §The oil.

Module map
----------
kernels     every ``@njit`` kernel (tridiagonal, active-set LCP, mass-conserving, red-black PSOR)
            beside its plain numpy reference
reynolds    1-D/2-D finite-volume average Reynolds solvers, cavitation (Reynolds, JFO),
            superposition on a fixed cavitated set, load, moment, friction and flow integrals
roughness   Patir-Cheng flow factors and Greenwood-Tripp asperity contact
oil         the engine oil: grades, Walther/Vogel temperature laws, density, HTHS-anchored
            Cross shear thinning, Barus piezoviscosity, the liner's temperature profile
liner       the oil film on the liner, exact cells the skirt's lands and the rings sweep
"""
