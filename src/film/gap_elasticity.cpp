#include "film/gap_elasticity.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "elastic/operator_cache.hpp"
#include "film/elastic_bodies.hpp"

namespace pg::film {

std::shared_ptr<const GapElasticity> make_gap_elasticity(const io::Case& c,
                                                         const std::filesystem::path& cache_dir) {
  if (c.elastic.model == io::ElasticModel::kRigid) return nullptr;
  auto g = std::make_shared<GapElasticity>();
  g->model = c.elastic.model;
  g->remove_piston_rigid_motion = c.elastic.piston_rigid_motion == io::PistonRigidMotion::kRemoved;
  if (c.elastic.model == io::ElasticModel::kLocal) {
    g->bore_compliance = c.elastic.bore_compliance.value_or(0.0);
    g->piston_compliance = c.elastic.piston_compliance.value_or(0.0);
    return g;
  }
  for (const elastic::BodySpec& spec : {bushing_body(c), piston_body(c)}) {
    const std::string description = elastic::canonical_description(spec);
    const std::filesystem::path file = cache_dir / elastic::cache_file_name(spec, description);
    elastic::CacheRead r = elastic::read_operator(file, description);
    if (r.status != elastic::CacheStatus::kLoaded) {
      throw InputError(fmt::format(
          "elastic.model = \"finite_element\": the {} operator '{}' is {} ({}); `pistongap "
          "run` and `pistongap sweep` build it, `pistongap elastic CASE` builds it on its own",
          spec.name(), file.string(), elastic::to_string(r.status), r.reason));
    }
    auto data = std::make_shared<const elastic::OperatorData>(std::move(r.data));
    if (spec.kind == elastic::BodyKind::kBushing) {
      g->bushing = std::move(data);
    } else {
      g->piston = std::move(data);
    }
  }
  return g;
}

}  // namespace pg::film
