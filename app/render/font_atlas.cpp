#include "app/render/font_atlas.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "engine/core/error.hpp"

#define STB_TRUETYPE_IMPLEMENTATION
#define STBTT_STATIC
#include <stb/stb_truetype.h>

namespace stewart::render {

namespace {

constexpr int kAtlasSize = 512;
struct CharRange {
  int first, count;
};
constexpr std::array<CharRange, 2> kRanges = {CharRange{32, 95}, CharRange{160, 96}};
constexpr int kSizeCount = 2;

float pixelSize(TextSize size) {
  return size == TextSize::Large ? FontAtlas::kLargePx : FontAtlas::kNormalPx;
}

}  // namespace

struct FontAtlas::Baked {
  // [size][range] packed glyphs.
  std::array<std::array<std::vector<stbtt_packedchar>, kRanges.size()>, kSizeCount> chars;
  std::array<float, kSizeCount> ascent{}, descent{}, line_height{}, cap_height{};
  std::vector<unsigned char> font_data;
  stbtt_fontinfo info{};

  // The glyph drawn for c, and its index in the range table for GetPackedQuad.
  std::pair<const stbtt_packedchar*, int> glyph(int size, char32_t c) const {
    for (std::size_t r = 0; r < kRanges.size(); ++r) {
      const int index = static_cast<int>(c) - kRanges[r].first;
      if (index >= 0 && index < kRanges[r].count) return {chars[size][r].data(), index};
    }
    return {chars[size][0].data(), '?' - kRanges[0].first};
  }
};

std::vector<char32_t> decodeUtf8(std::string_view s) {
  std::vector<char32_t> out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    int extra = 0;
    char32_t c = 0;
    if (b < 0x80) {
      c = b;
    } else if ((b & 0xE0) == 0xC0) {
      c = b & 0x1F;
      extra = 1;
    } else if ((b & 0xF0) == 0xE0) {
      c = b & 0x0F;
      extra = 2;
    } else if ((b & 0xF8) == 0xF0) {
      c = b & 0x07;
      extra = 3;
    } else {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    if (i + static_cast<std::size_t>(extra) >= s.size()) {  // truncated sequence
      out.push_back(0xFFFD);
      break;
    }
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const auto cb = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      if ((cb & 0xC0) != 0x80) {
        ok = false;
        break;
      }
      c = (c << 6) | (cb & 0x3F);
    }
    if (!ok) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    out.push_back(c);
    i += static_cast<std::size_t>(extra) + 1;
  }
  return out;
}

FontAtlas::FontAtlas(const std::filesystem::path& font_file) : baked_(std::make_unique<Baked>()) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(font_file, ec)) {
    throw InputError("font file " + font_file.string() + " not found; install fonts-dejavu-core");
  }
  std::ifstream in(font_file, std::ios::binary);
  baked_->font_data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  const unsigned char* data = baked_->font_data.data();
  if (baked_->font_data.empty() || stbtt_InitFont(&baked_->info, data, stbtt_GetFontOffsetForIndex(data, 0)) == 0) {
    throw std::runtime_error("font file " + font_file.string() + " is not a usable TrueType font");
  }
  atlas_width_ = atlas_height_ = kAtlasSize;
  atlas_.assign(static_cast<std::size_t>(kAtlasSize) * kAtlasSize, 0);
  stbtt_pack_context pack;
  if (stbtt_PackBegin(&pack, atlas_.data(), kAtlasSize, kAtlasSize, 0, 1, nullptr) == 0) {
    throw std::runtime_error("stb_truetype: cannot start packing the font atlas");
  }
  std::vector<stbtt_pack_range> ranges;
  for (int s = 0; s < kSizeCount; ++s) {
    for (std::size_t r = 0; r < kRanges.size(); ++r) {
      auto& chars = baked_->chars[static_cast<std::size_t>(s)][r];
      chars.resize(static_cast<std::size_t>(kRanges[r].count));
      stbtt_pack_range range{};
      range.font_size = pixelSize(static_cast<TextSize>(s));
      range.first_unicode_codepoint_in_range = kRanges[r].first;
      range.num_chars = kRanges[r].count;
      range.chardata_for_range = chars.data();
      ranges.push_back(range);
    }
  }
  const int packed = stbtt_PackFontRanges(&pack, data, 0, ranges.data(), static_cast<int>(ranges.size()));
  stbtt_PackEnd(&pack);
  if (packed == 0) throw std::runtime_error("font atlas: glyphs of " + font_file.string() + " do not fit");
  int ascent = 0, descent = 0, line_gap = 0;
  stbtt_GetFontVMetrics(&baked_->info, &ascent, &descent, &line_gap);
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  if (stbtt_GetCodepointBox(&baked_->info, 'H', &x0, &y0, &x1, &y1) == 0) y1 = ascent * 3 / 4;
  for (int s = 0; s < kSizeCount; ++s) {
    const float scale = stbtt_ScaleForPixelHeight(&baked_->info, pixelSize(static_cast<TextSize>(s)));
    baked_->ascent[static_cast<std::size_t>(s)] = scale * static_cast<float>(ascent);
    baked_->descent[static_cast<std::size_t>(s)] = -scale * static_cast<float>(descent);
    baked_->line_height[static_cast<std::size_t>(s)] = scale * static_cast<float>(ascent - descent + line_gap);
    baked_->cap_height[static_cast<std::size_t>(s)] = scale * static_cast<float>(y1);
  }
}

FontAtlas::~FontAtlas() = default;

const FontAtlas& FontAtlas::shared() {
  static const FontAtlas atlas;
  return atlas;
}

float FontAtlas::measureText(std::string_view utf8, TextSize size) const {
  const int s = static_cast<int>(size);
  float width = 0.0f;
  for (char32_t c : decodeUtf8(utf8)) {
    const auto [chars, index] = baked_->glyph(s, c);
    width += chars[index].xadvance;
  }
  return width;
}

float FontAtlas::ascent(TextSize size) const {
  return baked_->ascent[static_cast<std::size_t>(size)];
}
float FontAtlas::descent(TextSize size) const {
  return baked_->descent[static_cast<std::size_t>(size)];
}
float FontAtlas::lineHeight(TextSize size) const {
  return baked_->line_height[static_cast<std::size_t>(size)];
}
float FontAtlas::capHeight(TextSize size) const {
  return baked_->cap_height[static_cast<std::size_t>(size)];
}

std::vector<GlyphQuad> FontAtlas::layout(std::string_view utf8, float x, float baseline_y, TextSize size) const {
  const int s = static_cast<int>(size);
  std::vector<GlyphQuad> quads;
  float pen_x = std::round(x);
  float pen_y = std::round(baseline_y);
  for (char32_t c : decodeUtf8(utf8)) {
    const auto [chars, index] = baked_->glyph(s, c);
    stbtt_aligned_quad q;
    stbtt_GetPackedQuad(chars, atlas_width_, atlas_height_, index, &pen_x, &pen_y, &q, 1);
    if (q.x1 > q.x0 && q.y1 > q.y0) quads.push_back({q.x0, q.y0, q.x1, q.y1, q.s0, q.t0, q.s1, q.t1});
  }
  return quads;
}

}  // namespace stewart::render
