#define BOOST_TEST_MODULE sweep_parts
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "studies/sweep/cluster.h"
#include "studies/sweep/heatmap.h"
#include "studies/sweep/journal.h"
#include "studies/sweep/runner.h"
#include "studies/sweep/status.h"

using namespace concord;

BOOST_AUTO_TEST_CASE(point_statuses_parse_and_print_as_the_outputs_write_them) {
  for (const PointStatus s : kPointStatuses) BOOST_TEST((ParsePointStatus(ToString(s)) == s));
  BOOST_TEST(ToString(PointStatus::kDiverged) == "diverged");
  BOOST_TEST(!ParsePointStatus("OK").has_value());
  BOOST_CHECK_THROW(PointStatusOf("exploded"), std::logic_error);
}

BOOST_AUTO_TEST_CASE(status_counts_list_only_the_statuses_that_occur) {
  StatusCounts c;
  BOOST_TEST(c.ToJson().dump() == "{}");
  c.Add(PointStatus::kOk);
  c.Add(PointStatus::kOk);
  c.Add(PointStatus::kFailed);
  BOOST_TEST(c[PointStatus::kOk] == 2);
  BOOST_TEST(c[PointStatus::kDiverged] == 0);
  BOOST_TEST(c.ToJson().dump() == "{\"failed\":1,\"ok\":2}");
}

BOOST_AUTO_TEST_CASE(a_journal_line_reads_back_and_foreign_lines_are_refused) {
  SweepPointResult r;
  r.index = 3;
  r.status = PointStatus::kDiverged;
  r.cells = {"3", "proposed", "diverged"};
  r.json = "{\"index\":3}";
  r.wall_s = 0.25;
  const std::string line = JournalLine(r, 2);
  BOOST_TEST(line.back() == '\n');
  const auto e = ParseJournalLine(line, 3, 10);
  BOOST_TEST_REQUIRE(e.has_value());
  BOOST_TEST(e->rank == 2);
  BOOST_TEST(e->result.index == 3);
  BOOST_TEST((e->result.status == PointStatus::kDiverged));
  BOOST_TEST(e->result.cells == r.cells);
  BOOST_TEST(e->result.json == r.json);
  BOOST_TEST(e->result.wall_s == 0.25);

  BOOST_TEST(!ParseJournalLine(line.substr(0, line.size() / 2), 3, 10));  // torn
  BOOST_TEST(!ParseJournalLine(line, 4, 10));                             // another width
  BOOST_TEST(!ParseJournalLine(line, 3, 3));                              // index outside the points
  std::string foreign = JournalLine(r, 0);
  const std::string field = "\"status\":\"diverged\"";
  foreign.replace(foreign.find(field), field.size(), "\"status\":\"exploded\"");
  BOOST_TEST(!ParseJournalLine(foreign, 3, 10));                          // unknown status
}

BOOST_AUTO_TEST_CASE(one_rank_runs_every_point_not_done) {
  Cluster cluster;  // not under a launcher: one rank
  std::vector<SweepPoint> points(5);
  for (int k = 0; k < 5; ++k) points[k].index = k;
  const SweepShare share = ShareOfRank(points, {1, 3}, cluster);
  BOOST_TEST(share.todo == 3u);
  BOOST_TEST(share.remote == 0u);
  BOOST_TEST_REQUIRE(share.mine.size() == 3u);
  BOOST_TEST(share.mine[0]->index == 0);
  BOOST_TEST(share.mine[1]->index == 2);
  BOOST_TEST(share.mine[2]->index == 4);
}

BOOST_AUTO_TEST_CASE(cells_reach_halfway_to_the_neighbours) {
  SweepAxis lin;
  lin.values = {"1", "2", "4"};
  const auto e = CellEdges(lin);
  BOOST_TEST_REQUIRE(e.size() == 4u);
  BOOST_TEST(e[0] == 0.5);
  BOOST_TEST(e[1] == 1.5);
  BOOST_TEST(e[2] == 3.0);
  BOOST_TEST(e[3] == 5.0);

  SweepAxis lg = lin;
  lg.scale = AxisScale::kLog;
  lg.values = {"1", "100"};
  const auto g = CellEdges(lg);
  BOOST_TEST(g[0] == 0.1, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(g[1] == 10.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(g[2] == 1000.0, boost::test_tools::tolerance(1e-12));

  BOOST_TEST(CellNumber("2.5") == 2.5);
  BOOST_TEST(std::isnan(CellNumber("")));
  BOOST_TEST(std::isnan(CellNumber("fig3")));
}
