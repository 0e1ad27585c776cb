// Official R2R results files: read (list or speaker-follower dict format, .gz transparently) and write.
// Usage: auto results = avln::evaluation::read_results("random_agent.json.gz");
//        avln::evaluation::write_results("out.json", results);
//
// List format (MP `eval.py`): [{"instr_id": "<path_id>_<k>", "trajectory": [[viewpoint, heading, elevation],
// ...]}]. Dict format (speaker_follower `write_results`): {"<instr_id>": {"instr_id": ..., "trajectory":
// [...]}, ...}; a value may also be the trajectory array itself. Entries keep the file order; other fields
// are ignored.
#pragma once

#include <avln/graph/data/trajectory.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace avln::evaluation {

// Parses a results document; `source` names it in errors. Throws evaluation::Error naming the file
// and the instr_id (or entry position) on bad input; read_results throws graph::Error for unreadable files.
std::vector<graph::EpisodeResult> parse_results(const std::string& json, const std::string& source);
std::vector<graph::EpisodeResult> read_results(const std::filesystem::path& file);

// The list format as JSON text, and written atomically (gzip for a ".gz" path).
std::string results_to_json(const std::vector<graph::EpisodeResult>& results);
void write_results(const std::filesystem::path& file, const std::vector<graph::EpisodeResult>& results);

}  // namespace avln::evaluation
