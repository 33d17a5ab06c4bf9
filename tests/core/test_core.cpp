#include <gtest/gtest.h>

#include <cmath>

#include "mscale/core/error.h"
#include "mscale/core/huge_pages.h"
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
  // 2^64 bytes and beyond (fuzz_option_parsers: the conversion to uint64 was undefined).
  EXPECT_THROW(parseByteSize("16777216T", "m"), UsageError);
  EXPECT_THROW(parseByteSize("1e30G", "m"), UsageError);
  EXPECT_EQ(parseByteSize("16777215T", "m"), 16777215ull << 40);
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

TEST(HugeVector, LargeArraysAreAlignedAndHoldTheirValues) {
  // 24 MB (mapped on a 2 MB boundary, trimmed at both ends) and 8 kB (from malloc); growing
  // moves the large one to a new mapping.
  HugeVector<double> big(3 << 20), small(1024);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(big.data()) % (2u << 20), 0u);
  for (size_t i = 0; i < big.size(); ++i) big[i] = double(i);
  for (size_t i = 0; i < small.size(); ++i) small[i] = double(i);
  big.resize(big.size() + (5 << 20), -1.0);
  double sum = 0;
  for (size_t i = 0; i < size_t(3 << 20); ++i) sum += big[i];
  const double n = double(3 << 20);
  EXPECT_EQ(sum, n * (n - 1) / 2);  // exact: every partial sum is an integer below 2^53
  EXPECT_EQ(big.back(), -1.0);
  EXPECT_EQ(small[1023], 1023.0);
  HugeVector<double>().swap(big);  // unmapped: a second array maps again
  HugeVector<double> again(3 << 20, 2.0);
  EXPECT_EQ(again[12345], 2.0);
}
