// The data of a training command (avln train follower | active | speaker): the R2R files, their scans,
// the training episodes and the validation sets with their evaluators.
// Usage: avln::cli::TrainingData d(data, o.train, o.val, o.variant);  d.train_episodes ...
#pragma once

#include <algorithm>
#include <avln/evaluation/evaluator.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/observation_source.hpp>
#include <avln/policy/trainer.hpp>
#include <avln/policy/training_run.hpp>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace avln::cli {

// The scans, training episodes and validation sets (with their evaluators) of a training command.
// Built in place (the evaluators and the validator refer to its members).
struct TrainingData {
  std::vector<graph::Dataset> train_sets, val_sets, augment_sets;
  std::vector<std::string> scan_names;
  std::vector<std::string> train_scans;  // the scans of the training files, in first-seen order
  graph::ScanSet scans;
  std::vector<graph::Episode> train_episodes;
  std::vector<graph::Episode> augment_episodes;  // of --augment files (their scans are loaded, not trained on
                                                 // for the object vocabulary)
  std::vector<policy::ValidationSet> validation;
  std::vector<std::unique_ptr<evaluation::Evaluator>> evaluators;

  // Throws graph::Error for a bad file, an unknown scan or viewpoint.
  TrainingData(const std::filesystem::path& data, const std::vector<std::string>& train,
               const std::vector<std::string>& val, const std::string& variant,
               const std::vector<std::string>& augment = {})
      : TrainingData(train, val, augment) {
    scans = graph::ScanSet::load(data / "connectivity", scan_names);
    for (const auto& d : train_sets) {
      d.validate(scans);
      train_episodes.insert(train_episodes.end(), d.episodes().begin(), d.episodes().end());
    }
    for (const auto& d : augment_sets) {
      d.validate(scans);
      augment_episodes.insert(augment_episodes.end(), d.episodes().begin(), d.episodes().end());
    }
    for (std::size_t i = 0; i < val_sets.size(); ++i) {
      val_sets[i].validate(scans);
      validation.push_back({std::filesystem::path(val[i]).stem().string(), val_sets[i].episodes()});
      evaluators.push_back(std::make_unique<evaluation::Evaluator>(
          scans, val_sets[i].episodes(),
          evaluation::Options{.variant = evaluation::resolve_variant(variant, val_sets[i], val[i])}));
    }
  }
  TrainingData(const TrainingData&) = delete;
  TrainingData& operator=(const TrainingData&) = delete;

  // Throws policy::Error naming the validation file for episodes without observations.
  void check_validation(const planners::ObservationSource& observations,
                        const std::vector<std::string>& val) const {
    for (std::size_t i = 0; i < validation.size(); ++i)
      policy::check_observations(scans, observations, validation[i].episodes, val[i]);
  }

  policy::Validator validator() const {
    return [this](const policy::ValidationSet& set, const std::vector<graph::EpisodeResult>& results) {
      for (std::size_t i = 0; i < validation.size(); ++i)
        if (&validation[i] == &set) {
          const auto s = evaluators[i]->evaluate(results, set.name).summary;
          return policy::ValidationScore{s.success_rate, s.spl};
        }
      return policy::ValidationScore{};
    };
  }

 private:
  // Reads the files and names their scans.
  TrainingData(const std::vector<std::string>& train, const std::vector<std::string>& val,
               const std::vector<std::string>& augment) {
    std::set<std::string> seen;
    auto add_scans = [&](const graph::Dataset& d, std::vector<std::string>* also) {
      for (const auto& s : d.scans()) {
        if (seen.insert(s).second) scan_names.push_back(s);
        if (also && std::find(also->begin(), also->end(), s) == also->end()) also->push_back(s);
      }
    };
    for (const auto& f : train) add_scans(train_sets.emplace_back(graph::Dataset::load(f)), &train_scans);
    for (const auto& f : val) add_scans(val_sets.emplace_back(graph::Dataset::load(f)), nullptr);
    for (const auto& f : augment) add_scans(augment_sets.emplace_back(graph::Dataset::load(f)), nullptr);
  }
};

}  // namespace avln::cli
