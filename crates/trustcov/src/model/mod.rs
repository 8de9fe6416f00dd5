//! The paper's model: sensor models gamma (eq. 7), the position law (eq. 8),
//! the trust-weight adaptation laws (eqs. 9 and 14) and the coverage costs
//! (eqs. 2 and 4).
