"""Normal contact models. Every module answers the same questions, as pure scalar
``@njit`` functions with identical signatures, so the composer can plug any of them in:

``pulloff_distance(R, c)``     how far beyond touch (δ < 0) a contact can persist
``touching(δ, R, c, was)``      is the pair in contact (``was``: contact flag from history)
``contact_radius(δ, R, c, a)`` contact radius a (``a``: last step's value, a warm start)
``force(δ, v_n, a, R, m, c)``  (F_n, F_n,c): normal force (positive = repulsive) and the force
                                handed to the Coulomb limit of friction (and rolling)
``tangential_coefficients(δ, a, R, m, c)``  (k_t, γ_t) for the tangential model
``spring_force(δ, a, R, m, c)``  the elastic spring force k_n δ (no dashpot, no adhesion: for
                                ``jkr*`` the Hertz force), which rolling friction cdt uses (spec §6)

R is R*, m is m*, c the coefficient row of the type pair (``contact/coefficients.py``).
"""
