// decoder/tetspray.h promises that every function accepts a NULL decoder (what create() returns
// when out of memory): this calls each one with NULL and checks what it returns.
#include <gtest/gtest.h>

#include <cstring>

#include "decoder/tetspray.h"

namespace {

TEST(DecoderCApiNull, EveryFunctionAcceptsANullDecoder) {
  tetspray_decoder* d = nullptr;
  const uint8_t bytes[4] = {'T', 'S', 'P', 'R'};
  EXPECT_EQ(tetspray_decoder_append(d, bytes, sizeof bytes), TETSPRAY_ERROR);
  EXPECT_EQ(tetspray_decoder_append(d, nullptr, 0), TETSPRAY_ERROR);
  EXPECT_EQ(tetspray_decoder_status(d), TETSPRAY_ERROR);
  EXPECT_EQ(tetspray_decoder_error(d), TETSPRAY_E_OUT_OF_MEMORY);
  ASSERT_NE(tetspray_decoder_error_message(d), nullptr);
  EXPECT_NE(std::strstr(tetspray_decoder_error_message(d), "out of memory"), nullptr);
  EXPECT_EQ(tetspray_decoder_total_lods(d), 0u);
  EXPECT_EQ(tetspray_decoder_final_vertex_count(d), 0u);
  EXPECT_EQ(tetspray_decoder_final_tet_count(d), 0u);
  EXPECT_EQ(tetspray_decoder_stream_bytes(d), 0u);
  double box[6] = {1, 2, 3, 4, 5, 6};
  tetspray_decoder_bounds(d, box);
  for (double b : box) EXPECT_EQ(b, 0.0);
  tetspray_decoder_bounds(d, nullptr);
  EXPECT_EQ(tetspray_decoder_lod_count(d), 0u);
  EXPECT_EQ(tetspray_decoder_vertex_count(d), 0u);
  EXPECT_EQ(tetspray_decoder_tet_count(d), 0u);
  EXPECT_EQ(tetspray_decoder_positions_f32(d), nullptr);
  EXPECT_EQ(tetspray_decoder_positions_f64(d), nullptr);
  EXPECT_EQ(tetspray_decoder_tets(d), nullptr);
  uint32_t count = 7;
  EXPECT_EQ(tetspray_decoder_boundary_triangles(d, &count), nullptr);
  EXPECT_EQ(count, 0u);
  EXPECT_EQ(tetspray_decoder_boundary_triangles(d, nullptr), nullptr);
  count = 7;
  EXPECT_EQ(tetspray_decoder_boundary_tets(d, &count), nullptr);
  EXPECT_EQ(count, 0u);
  EXPECT_EQ(tetspray_decoder_boundary_tets(d, nullptr), nullptr);
  EXPECT_EQ(tetspray_decoder_field_count(d), 0u);
  EXPECT_EQ(tetspray_decoder_field_name(d, 0), nullptr);
  EXPECT_EQ(tetspray_decoder_field_components(d, 0), 0u);
  EXPECT_EQ(tetspray_decoder_field_values(d, 0), nullptr);
  count = 7;
  EXPECT_EQ(tetspray_decoder_permutation(d, &count), nullptr);
  EXPECT_EQ(count, 0u);
  tetspray_decoder_destroy(d);
}

// A fresh decoder has no level yet: its arrays are NULL, its counts 0.
TEST(DecoderCApiNull, NoArraysBeforeTheFirstLevel) {
  tetspray_decoder* d = tetspray_decoder_create(UINT32_MAX);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(tetspray_decoder_status(d), TETSPRAY_NEED_MORE_DATA);
  EXPECT_EQ(tetspray_decoder_positions_f32(d), nullptr);
  EXPECT_EQ(tetspray_decoder_positions_f64(d), nullptr);
  EXPECT_EQ(tetspray_decoder_tets(d), nullptr);
  uint32_t count = 7;
  EXPECT_EQ(tetspray_decoder_boundary_triangles(d, &count), nullptr);
  EXPECT_EQ(count, 0u);
  count = 7;
  EXPECT_EQ(tetspray_decoder_boundary_tets(d, &count), nullptr);
  EXPECT_EQ(count, 0u);
  // NULL data with a size is no data, not a read of address 0.
  EXPECT_EQ(tetspray_decoder_append(d, nullptr, 1000), TETSPRAY_NEED_MORE_DATA);
  EXPECT_EQ(tetspray_decoder_error(d), TETSPRAY_OK);
  tetspray_decoder_destroy(d);
}

}  // namespace
