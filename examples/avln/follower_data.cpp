#include "follower_data.hpp"

#include <avln/detail/json.hpp>

namespace avln::cli {
namespace {

FollowerObservations make(const std::filesystem::path& bbox, const graph::ScanSet& scans,
                          graph::ObjectEncoding e) {
  FollowerObservations out;
  out.objects = std::make_unique<graph::ObjectObservations>(graph::ObjectObservations::load(bbox, scans, e));
  out.features = std::make_unique<planners::ObservationFeatures>(*out.objects);
  detail::JsonWriter w;
  w.raw("{").key("kind").str("objects").raw(", ").key("weight").str("area_fraction").raw(", ");
  w.key("normalisation").str("l1").raw(", ").key("vocabulary").raw("[");
  for (std::size_t i = 0; i < e.vocabulary.size(); ++i) (i ? w.raw(", ") : w).str(e.vocabulary[i]);
  w.raw("]}");
  out.spec = w.take();
  return out;
}

graph::ObjectEncoding encoding() {
  graph::ObjectEncoding e;
  e.weight = graph::ObjectWeight::area_fraction;
  e.normalisation = graph::Normalisation::l1;
  return e;
}

}  // namespace

FollowerObservations FollowerObservations::build(const std::filesystem::path& bbox,
                                                 const graph::ScanSet& scans,
                                                 const std::vector<std::string>& vocabulary_scans,
                                                 std::size_t min_count) {
  auto e = encoding();
  e.min_count = min_count;
  {
    std::vector<graph::Scan> subset;
    for (const auto& name : vocabulary_scans) subset.push_back(scans.scan(name));
    const auto train_only = graph::ScanSet::from_scans(std::move(subset), 1);
    e.vocabulary = graph::ObjectObservations::load(bbox, train_only, e).vocabulary();
  }
  if (e.vocabulary.empty())
    throw graph::Error(bbox.string(), "vocabulary", "no object word occurs often enough");
  return make(bbox, scans, std::move(e));
}

FollowerObservations FollowerObservations::from_spec(const std::filesystem::path& bbox,
                                                     const graph::ScanSet& scans, const std::string& spec,
                                                     const std::string& source) {
  simdjson::dom::parser parser;
  const auto obj = detail::object(detail::parse_json(parser, spec, source), source, "observations");
  const auto kind =
      detail::string(detail::field(obj, "kind", source, "observations"), source, "observations kind");
  if (kind != "objects") throw graph::Error(source, "observations kind", "unsupported '" + kind + "'");
  auto e = encoding();
  for (auto word :
       detail::array(detail::field(obj, "vocabulary", source, "observations"), source, "vocabulary"))
    e.vocabulary.push_back(detail::string(word, source, "vocabulary"));
  return make(bbox, scans, std::move(e));
}

}  // namespace avln::cli
