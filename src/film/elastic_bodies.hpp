// The case's elastic solids as elastic::BodySpec (docs/model.md §13): the bushing (block-fixed,
// its axial coordinate from the case-side edge z_case) and the piston (piston-fixed, from its
// head end ζ = −l_hc). Materials from [surfaces], the rest from [elastic].
#pragma once

#include "elastic/body.hpp"
#include "io/case.hpp"

namespace pg::film {

elastic::BodySpec bushing_body(const io::Case& c);
elastic::BodySpec piston_body(const io::Case& c);

}  // namespace pg::film
