// Independent weights from text, and weights from a data record.
#include <gtest/gtest.h>

#include "multimorph/blend/weights.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/csv.h"

namespace mm {
namespace {

TEST(ParseWeights, ByPositionAndByName) {
  const std::vector<std::string> names = {"cube", "G", "cylinder"};
  EXPECT_EQ(parse_weights("0.25, 0.25,0.5", names), (std::vector<double>{0.25, 0.25, 0.5}));
  EXPECT_EQ(parse_weights("cylinder=0.5,G=-0.25", names), (std::vector<double>{0.0, -0.25, 0.5}));
  EXPECT_EQ(parse_weights("1,2", names, 0), (std::vector<double>{0.0, 1.0, 2.0}));
  EXPECT_EQ(parse_weights("1,2", names, 1), (std::vector<double>{1.0, 0.0, 2.0}));
  EXPECT_THROW((void)parse_weights("1,2", names), InvalidInput);
  EXPECT_THROW((void)parse_weights("1,2,x", names), InvalidInput);
  EXPECT_THROW((void)parse_weights("1,2,inf", names), InvalidInput);
  EXPECT_THROW((void)parse_weights("cone=1", names), InvalidInput);
  EXPECT_THROW((void)parse_weights("G=1,G=2", names), InvalidInput);
  EXPECT_THROW((void)parse_weights("G=1,2", names), InvalidInput);
  EXPECT_THROW((void)parse_weights("", names), InvalidInput);
}

TEST(DataWeights, MinMaxNormalizedRecord) {
  const DataTable t = parse_csv("city,income,age,flag\nPrague,30,40,x\nBrno,10,35,y\nOstrava,20,45,z\n", "t.csv");
  const auto w = record_weights(t, 2, {"-", "income", "age"});
  EXPECT_EQ(w, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(record_weights(t, 0, {"income"}, {.normalization = Normalization::none}), (std::vector<double>{30.0}));
  EXPECT_THROW((void)record_weights(t, 0, {"flag"}), InvalidInput);    // not numbers
  EXPECT_THROW((void)record_weights(t, 0, {"height"}), InvalidInput);  // no such column
  EXPECT_THROW((void)record_weights(t, 3, {"income"}), InvalidInput);  // no such record
  const DataTable constant = parse_csv("a\n5\n5\n", "c.csv");
  EXPECT_EQ(record_weights(constant, 1, {"a"}), (std::vector<double>{0.0}));
}

TEST(DataWeights, TableWeightsNormalizeEveryRecord) {
  const DataTable t = parse_csv("a,b\n3,7\n1,7\n2,7\n1,7\n", "t.csv");
  const TableWeights mm = table_weights(t, {"a", "-", "b"});
  EXPECT_EQ(mm.weights, (std::vector<std::vector<double>>{{1, 0, 0}, {0, 0, 0}, {0.5, 0, 0}, {0, 0, 0}}));
  EXPECT_EQ(mm.min, (std::vector<double>{1, 0, 7}));
  EXPECT_EQ(mm.max, (std::vector<double>{3, 0, 7}));
  // Ranks 3, 0.5, 2, 0.5 (the two 1s share ranks 0 and 1) over 3; a constant column 0.
  const TableWeights rank = table_weights(t, {"a", "b"}, {.normalization = Normalization::rank});
  EXPECT_EQ(rank.weights, (std::vector<std::vector<double>>{{1, 0}, {0.5 / 3, 0}, {2.0 / 3, 0}, {0.5 / 3, 0}}));
  const TableWeights raw = table_weights(t, {"a"}, {.normalization = Normalization::none});
  EXPECT_EQ(raw.weights[0], (std::vector<double>{3}));
  EXPECT_EQ(record_weights(t, 2, {"a"}, {.normalization = Normalization::rank}), (std::vector<double>{2.0 / 3}));
  EXPECT_EQ(parse_normalization("rank"), Normalization::rank);
  EXPECT_EQ(to_string(Normalization::minmax), "minmax");
  EXPECT_THROW((void)parse_normalization("zscore"), InvalidInput);
}

TEST(DataWeights, BadCellsNameTheFileLineRecordAndColumn) {
  auto message = [](const std::string& csv, const std::string& column) {
    try {
      (void)table_weights(parse_csv(csv, "d.csv"), {column});
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("x,y\n1,2\n\n\"3\",\n", "y"), "d.csv:4: record 1, column 'y': missing value (empty cell)");
  EXPECT_EQ(message("x,y\n1,2\n3,two\n", "y"), "d.csv:3: record 1, column 'y': 'two' is not a finite number");
  EXPECT_EQ(message("x,y\n1,2\n", "z"), "d.csv: no column 'z' (columns: x, y)");
  // A table made in code has no lines: the record number alone.
  const DataTable t{.source = "t", .columns = {"x"}, .records = {{"nan"}}, .lines = {}};
  EXPECT_THROW((void)table_weights(t, {"x"}), InvalidInput);
}

}  // namespace
}  // namespace mm
