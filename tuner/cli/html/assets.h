// The text `ringtune html` writes into its pages, embedded at build time by
// tuner/cli/html/embed_html.cmake: the pinned plotly.js bundle and the page's own body,
// stylesheet and script (tuner/cli/html/page.*).
#pragma once

namespace ringtune {

extern const char* const kPlotlyJs;       ///< node_modules/plotly.js-dist-min/plotly.min.js
extern const char* const kPlotlyVersion;  ///< its version, from its package.json
extern const char* const kPageBody;       ///< page.html: the body's markup
extern const char* const kPageCss;        ///< page.css
extern const char* const kPageJs;         ///< page.js: reads the data, draws, links the views

}  // namespace ringtune
