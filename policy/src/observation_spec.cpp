#include <avln/detail/json.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/observation_spec.hpp>
#include <set>
#include <string_view>

namespace avln::policy {
namespace {

// The spec's text form of a graph enum (graph's EnumNames); an unknown name is an error naming the item.
template <class E>
E parse_name(const std::string& text, const std::string& source, const std::string& item) {
  if (const auto value = parse_enum<E>(text)) return *value;
  throw Error(source, item, "unknown '" + text + "' (expected " + enum_choices<E>() + ")");
}

const std::set<std::string_view> kFields{"kind",       "weight",        "normalisation",
                                         "hash_dims",  "allow_missing", "angle_size",
                                         "vocabulary", "view_encoding", "graph_features"};

}  // namespace

std::string ObservationSpec::to_json() const {
  avln::detail::JsonWriter w;
  w.raw("{").key("kind").str("objects").raw(", ").key("weight").str(enum_name(weight)).raw(", ");
  w.key("normalisation").str(enum_name(normalisation)).raw(", ");
  w.key("hash_dims").num(hash_dims).raw(", ").key("allow_missing").raw(allow_missing ? "true" : "false");
  w.raw(", ").key("angle_size").num(angle_size).raw(", ").key("vocabulary").raw("[");
  for (std::size_t i = 0; i < vocabulary.size(); ++i) (i ? w.raw(", ") : w).str(vocabulary[i]);
  w.raw("], ").key("view_encoding").str(enum_name(view_encoding)).raw(", ").key("graph_features");
  w.raw(graph_features ? "true}" : "false}");
  return w.take();
}

ObservationSpec ObservationSpec::from_json(const std::string& json, const std::string& source) {
  simdjson::dom::parser parser;
  const auto obj = avln::detail::object<Error>(avln::detail::parse_json<Error>(parser, json, source), source,
                                               "observations");
  for (const auto field : obj)
    if (!kFields.count(field.key))
      throw Error(source, "observations " + std::string(field.key), "unknown field");
  auto field = [&](const char* key) { return avln::detail::field<Error>(obj, key, source, "observations"); };
  auto item = [](const char* key) { return std::string("observations ") + key; };
  ObservationSpec s;
  const auto kind = avln::detail::string<Error>(field("kind"), source, item("kind"));
  if (kind != "objects") throw Error(source, item("kind"), "unknown '" + kind + "' (expected objects)");
  s.weight = parse_name<graph::ObjectWeight>(
      avln::detail::string<Error>(field("weight"), source, item("weight")), source, item("weight"));
  s.normalisation = parse_name<graph::Normalisation>(
      avln::detail::string<Error>(field("normalisation"), source, item("normalisation")), source,
      item("normalisation"));
  const auto hash_dims = avln::detail::integer<Error>(field("hash_dims"), source, item("hash_dims"));
  if (hash_dims < 0) throw Error(source, item("hash_dims"), "must not be negative");
  s.hash_dims = static_cast<std::size_t>(hash_dims);
  s.allow_missing = avln::detail::boolean<Error>(field("allow_missing"), source, item("allow_missing"));
  const auto angle = avln::detail::integer<Error>(field("angle_size"), source, item("angle_size"));
  if (angle < 4 || angle % 4 != 0 || angle > 1 << 16)
    throw Error(source, item("angle_size"), "must be a positive multiple of 4");
  s.angle_size = static_cast<int>(angle);
  for (const auto word : avln::detail::array<Error>(field("vocabulary"), source, item("vocabulary")))
    s.vocabulary.push_back(avln::detail::string<Error>(word, source, item("vocabulary")));
  if (s.vocabulary.empty() == (s.hash_dims == 0))
    throw Error(source, item("vocabulary"), "give either a vocabulary or hash_dims > 0");
  if (avln::detail::has_field(obj, "view_encoding"))
    s.view_encoding = parse_name<ViewEncoding>(
        avln::detail::string<Error>(field("view_encoding"), source, item("view_encoding")), source,
        item("view_encoding"));
  if (s.view_encoding == ViewEncoding::tied_words && s.hash_dims > 0)
    throw Error(source, item("view_encoding"), "tied_words needs a vocabulary, not hash_dims");
  if (avln::detail::has_field(obj, "graph_features"))
    s.graph_features = avln::detail::boolean<Error>(field("graph_features"), source, item("graph_features"));
  return s;
}

ObservationSpec ObservationSpec::from_data(const std::filesystem::path& bbox, const graph::ScanSet& scans,
                                           const std::vector<std::string>& vocabulary_scans,
                                           std::size_t min_count) {
  ObservationSpec s;
  auto e = s.encoding();
  e.min_count = min_count;
  std::vector<graph::Scan> subset;
  for (const auto& name : vocabulary_scans) subset.push_back(scans.scan(name));
  const auto vocabulary_set = graph::ScanSet::from_scans(std::move(subset), 1);
  s.vocabulary = graph::ObjectObservations::load(bbox, vocabulary_set, e).vocabulary();
  if (s.vocabulary.empty())
    throw Error(bbox.string(), "vocabulary",
                "no object word occurs in at least " + std::to_string(min_count) + " entries");
  return s;
}

int ObservationSpec::graph_size() const { return graph_features ? planners::kGraphFeatureSize : 0; }

graph::ObjectEncoding ObservationSpec::encoding() const {
  graph::ObjectEncoding e;
  e.weight = weight;
  e.normalisation = normalisation;
  e.hash_dims = hash_dims;
  e.vocabulary = vocabulary;
  e.allow_missing = allow_missing;
  return e;
}

BuiltObservations build_observations(const ObservationSpec& spec, const std::filesystem::path& bbox,
                                     const graph::ScanSet& scans) {
  BuiltObservations out;
  out.objects = std::make_unique<graph::ObjectObservations>(
      graph::ObjectObservations::load(bbox, scans, spec.encoding()));
  out.features =
      std::make_unique<planners::ObservationFeatures>(*out.objects, spec.angle_size, spec.graph_features);
  return out;
}

}  // namespace avln::policy
