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
  EXPECT_EQ(record_weights(t, 0, {"income"}, {.normalize = false}), (std::vector<double>{30.0}));
  EXPECT_THROW((void)record_weights(t, 0, {"flag"}), InvalidInput);    // not numbers
  EXPECT_THROW((void)record_weights(t, 0, {"height"}), InvalidInput);  // no such column
  EXPECT_THROW((void)record_weights(t, 3, {"income"}), InvalidInput);  // no such record
  const DataTable constant = parse_csv("a\n5\n5\n", "c.csv");
  EXPECT_EQ(record_weights(constant, 1, {"a"}), (std::vector<double>{0.0}));
}

}  // namespace
}  // namespace mm
