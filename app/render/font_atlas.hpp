#pragma once
// Text for the renderers: glyphs of one TrueType font rasterised by
// stb_truetype into a single-channel atlas (CPU side, no GL here) at a few
// pixel sizes, with metrics for layout. The GL texture and the drawing live
// in the renderer that uses it (ChartRenderer).
//
// Characters: ASCII 32..126 and Latin-1 160..255 (so "°", "²", "µ", "±"),
// given as UTF-8; anything else is drawn as '?'.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

namespace stewart::render {

// The one place naming the font file (Debian package fonts-dejavu-core).
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

enum class TextSize { Normal = 0, Large = 1 };

// A glyph's quad in pixels (x right, y down) and its atlas coordinates (0..1).
struct GlyphQuad {
  float x0, y0, x1, y1;
  float s0, t0, s1, t1;
};

class FontAtlas {
 public:
  static constexpr float kNormalPx = 15.0f;
  static constexpr float kLargePx = 20.0f;

  // Reads and bakes the font. Throws stewart::InputError ("font file ... not
  // found; install fonts-dejavu-core") if the file is missing, or
  // std::runtime_error if it is not a usable TrueType font.
  explicit FontAtlas(const std::filesystem::path& font_file = kDefaultFontPath);
  ~FontAtlas();
  FontAtlas(const FontAtlas&) = delete;
  FontAtlas& operator=(const FontAtlas&) = delete;

  // The default font, baked once per process (thread-safe).
  static const FontAtlas& shared();

  // Horizontal advance of the whole string in pixels.
  float measureText(std::string_view utf8, TextSize size = TextSize::Normal) const;
  // Distance from the baseline up to the top of tall glyphs / down to the
  // bottom of descenders (both positive), and the line spacing, in pixels.
  float ascent(TextSize size = TextSize::Normal) const;
  float descent(TextSize size = TextSize::Normal) const;
  float lineHeight(TextSize size = TextSize::Normal) const;
  // Height of a capital letter above the baseline (for centring labels).
  float capHeight(TextSize size = TextSize::Normal) const;

  // Quads of the string with its pen starting at (x, baseline_y), y down,
  // snapped to whole pixels (the atlas maps 1:1 onto the image).
  std::vector<GlyphQuad> layout(std::string_view utf8, float x, float baseline_y,
                                TextSize size = TextSize::Normal) const;

  int atlasWidth() const { return atlas_width_; }
  int atlasHeight() const { return atlas_height_; }
  // atlasWidth() * atlasHeight() coverage bytes, rows top-down.
  const std::vector<std::uint8_t>& atlasPixels() const { return atlas_; }

 private:
  struct Baked;
  int atlas_width_ = 0, atlas_height_ = 0;
  std::vector<std::uint8_t> atlas_;
  std::unique_ptr<Baked> baked_;
};

// UTF-8 to code points; an invalid byte becomes U+FFFD.
std::vector<char32_t> decodeUtf8(std::string_view utf8);

}  // namespace stewart::render
