// Film fields to files: CSV tables and VTU (unwrapped and wrapped onto the piston).
#pragma once

#include <filesystem>
#include <string>

#include "film/film_types.hpp"

namespace pg::film {

/// One row per gap node: theta [rad], zeta [m], h [m], p [Pa], p_contact [Pa], p_total [Pa],
/// cavitated [1].
std::string fields_csv(const FilmFields& f);

/// Unwrapped (x = R θ, y = ζ; the seam column repeated at θ = 2π) or wrapped onto the piston
/// surface (R sin θ, R cos θ, ζ) in the piston frame; point arrays h, p, p_contact,
/// p_total, cavitated.
void write_field_vtu(const std::filesystem::path& file, const FilmFields& f, double radius,
                     bool wrapped);

}  // namespace pg::film
