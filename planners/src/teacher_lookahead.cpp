#include <fmt/format.h>

#include <avln/planners/error.hpp>
#include <avln/planners/teacher_lookahead.hpp>

namespace avln::planners {

using graph::VertexId;

namespace {

TeacherAction action_at(const Teacher& teacher, VertexId at, int view, VertexId goal,
                        std::vector<graph::Candidate>& candidates) {
  candidates = graph::panorama_candidates(teacher.scan(), at, view);
  return {at, view, teacher.candidate_index(candidates, at, goal), candidates.size()};
}

}  // namespace

std::vector<TeacherAction> teacher_lookahead(const Teacher& teacher, VertexId from, int view, VertexId goal,
                                             std::size_t steps) {
  std::vector<TeacherAction> out;
  std::vector<graph::Candidate> candidates;
  VertexId at = from;
  for (std::size_t s = 0; s <= steps; ++s) {
    const TeacherAction a = action_at(teacher, at, view, goal, candidates);
    out.push_back(a);
    if (a.is_stop()) break;
    at = candidates[a.candidate].viewpoint;
    view = candidates[a.candidate].point_id;
  }
  return out;
}

std::vector<TeacherAction> exploration_teacher_actions(const Teacher& teacher, VertexId from, int view,
                                                       std::span<const VertexId> exploration, VertexId goal) {
  std::vector<TeacherAction> out;
  std::vector<graph::Candidate> candidates;
  out.push_back(action_at(teacher, from, view, goal, candidates));
  VertexId at = from;
  for (std::size_t i = 0; i < exploration.size(); ++i) {
    const VertexId next = exploration[i];
    const graph::Candidate* through = nullptr;
    for (const graph::Candidate& c : candidates)
      if (c.viewpoint == next) through = &c;
    if (through == nullptr)
      throw Error(teacher.scan().name(), fmt::format("exploration entry {}", i),
                  fmt::format("{} is not a candidate of {}",
                              next < teacher.scan().size() ? teacher.scan().viewpoint_id(next)
                                                           : fmt::format("index {}", next),
                              teacher.scan().viewpoint_id(at)));
    at = next;
    const int arrival_view = through->point_id;  // read before `candidates` is replaced
    out.push_back(action_at(teacher, at, arrival_view, goal, candidates));
  }
  return out;
}

}  // namespace avln::planners
