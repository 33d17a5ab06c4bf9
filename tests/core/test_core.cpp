#include <gtest/gtest.h>

#include <cmath>

#include "mscale/core/error.h"
#include "mscale/core/json_writer.h"
#include "mscale/core/scalar_type.h"
#include "mscale/core/units.h"

using namespace mscale;

TEST(Units, ByteSizes) {
  EXPECT_EQ(parseByteSize("1G", "m"), 1ull << 30);
  EXPECT_EQ(parseByteSize("512M", "m"), 512ull << 20);
  EXPECT_EQ(parseByteSize("64kB", "m"), 64ull << 10);
  EXPECT_EQ(parseByteSize("1000", "m"), 1000u);
  EXPECT_THROW(parseByteSize("12Q", "m"), UsageError);
  EXPECT_THROW(parseByteSize("-1G", "m"), UsageError);
  EXPECT_THROW(parseByteSize("G", "m"), UsageError);
}

TEST(Units, DoubleLists) {
  EXPECT_EQ(parseDoubleList("1,-2.5,3e2", "v", 3), (std::vector<double>{1, -2.5, 300}));
  EXPECT_THROW(parseDoubleList("1,2", "v", 3), UsageError);
  EXPECT_THROW(parseDoubleList("1,,2", "v"), UsageError);
  EXPECT_THROW(parseDoubleList("1,x", "v"), UsageError);
  EXPECT_THROW(parseDoubleList("nan", "v"), UsageError);
}

TEST(Json, WriterEscapesAndNestsAndNullsNonFinite) {
  JsonWriter j;
  j.beginObject().key("a\"b").value("x\ny").key("n").value(std::nan("")).key("l").beginArray().value(1).value(2.5).endArray().endObject();
  EXPECT_EQ(j.str(), "{\"a\\\"b\": \"x\\ny\", \"n\": null, \"l\": [1, 2.5]}");
}

TEST(ScalarType, StoreAndLoadEveryType) {
  const ScalarType all[] = {ScalarType::Int8, ScalarType::UInt8, ScalarType::Int16, ScalarType::UInt16, ScalarType::Int32,
                            ScalarType::UInt32, ScalarType::Int64, ScalarType::UInt64, ScalarType::Float32, ScalarType::Float64};
  for (ScalarType t : all) {
    unsigned char b[8], r[8];
    storeScalar(b, t, 100);
    EXPECT_EQ(loadScalar(b, t, false), 100.0) << plyTypeName(t);
    for (size_t i = 0; i < scalarSize(t); ++i) r[i] = b[scalarSize(t) - 1 - i];
    EXPECT_EQ(loadScalar(r, t, true), 100.0) << plyTypeName(t);
  }
  unsigned char b[1];
  storeScalar(b, ScalarType::UInt8, 300);  // clamped, not wrapped
  EXPECT_EQ(loadScalar(b, ScalarType::UInt8, false), 255.0);
  ScalarType t;
  EXPECT_TRUE(parsePlyType("uint8", t));
  EXPECT_EQ(t, ScalarType::UInt8);
  EXPECT_FALSE(parsePlyType("flot", t));
}

TEST(Errors, ExitCodes) {
  EXPECT_EQ(InputError("f", "p").exitCode(), 2);
  EXPECT_EQ(UsageError("p").exitCode(), 2);
  EXPECT_EQ(IoError("f", "p").exitCode(), 1);
  EXPECT_STREQ(InputError("scan.ply", "vertex 3: bad").what(), "scan.ply: vertex 3: bad");
}
