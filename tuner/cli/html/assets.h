// The text `ringtune html` writes into its pages, embedded at build time by
// tuner/cli/html/embed_html.cmake: the pinned plotly.js and d3 bundles and the page's own
// body, stylesheet and script (tuner/cli/html/page.*).
#pragma once

namespace ringtune {

extern const char* const kPlotlyJs;       ///< node_modules/plotly.js-basic-dist-min/plotly-basic.min.js
extern const char* const kPlotlyVersion;  ///< its version, from its package.json
extern const char* const kD3Js;           ///< d3's LICENSE in a comment, then node_modules/d3/dist/d3.min.js
extern const char* const kD3Version;      ///< its version, from its package.json
extern const char* const kPageBody;       ///< page.html: the body's markup
extern const char* const kPageCss;        ///< page.css
extern const char* const kPageJs;         ///< page.js: reads the data, draws, links the views

}  // namespace ringtune
