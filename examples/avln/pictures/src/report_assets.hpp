// The report page's inline style sheet and script (html_report.cpp). The script filters the episode
// cards by outcome, scan and text (read from and written to the address too: #outcome=..&scan=..&text=..),
// shows at most kPage of the matches (more on request), gives the shown cards' pictures their src (so
// that hidden cards load nothing), and reports a picture that fails to load on the console.
#pragma once

namespace avln::pictures::report_assets {

inline constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 24px; color: #222; background: #fff; }
h1 { font-size: 22px; margin: 0 0 4px 0; }
p.subtitle { color: #666; margin: 0 0 18px 0; }
table#metrics { border-collapse: collapse; margin-bottom: 22px; }
table#metrics th, table#metrics td { border: 1px solid #ccc; padding: 4px 10px; text-align: right; }
table#metrics th:first-child, table#metrics td:first-child { text-align: left; }
table#metrics thead th { background: #f0f0f0; }
#filters { display: flex; gap: 14px; align-items: center; margin: 10px 0 16px 0; flex-wrap: wrap; }
#filters input[type=search] { width: 320px; }
#count { color: #555; }
article.episode { display: none; border: 1px solid #ddd; border-radius: 6px; padding: 10px 14px; margin: 0 0 14px 0; }
article.episode h3 { font-size: 15px; margin: 0 0 4px 0; }
article.episode p.instruction { margin: 4px 0 8px 0; }
span.badge { display: inline-block; border-radius: 4px; padding: 1px 7px; margin-right: 6px; font-size: 12px; }
span.success { background: #d8f3dc; color: #1b5e20; }
span.failure { background: #fde2e1; color: #8e1b14; }
div.pictures { display: flex; gap: 12px; flex-wrap: wrap; }
div.pictures figure { margin: 0; flex: 1 1 0; min-width: 300px; max-width: 640px; }
div.pictures img { width: 100%; height: auto; border: 1px solid #eee; }
div.pictures figcaption { font-size: 12px; color: #555; }
button#more { margin: 6px 0 30px 0; }
)css";

inline constexpr const char* kScript = R"js(
(function () {
  "use strict";
  var kPage = 40;
  var shown = kPage;
  var cards = Array.prototype.slice.call(document.querySelectorAll("article.episode"));
  var outcome = document.getElementById("outcome");
  var scan = document.getElementById("scan");
  var search = document.getElementById("search");
  var count = document.getElementById("count");
  var more = document.getElementById("more");
  function matches(card) {
    var o = outcome.value, outcomes = card.getAttribute("data-outcomes");
    if (o === "all-success" && outcomes.indexOf("0") >= 0) return false;
    if (o === "all-failure" && outcomes.indexOf("1") >= 0) return false;
    if (o.indexOf("success:") === 0 && outcomes.charAt(Number(o.slice(8))) !== "1") return false;
    if (o.indexOf("failure:") === 0 && outcomes.charAt(Number(o.slice(8))) !== "0") return false;
    if (scan.value && card.getAttribute("data-scan") !== scan.value) return false;
    var words = search.value.toLowerCase().split(/\s+/).filter(function (w) { return w.length > 0; });
    var text = card.getAttribute("data-text");
    return words.every(function (w) { return text.indexOf(w) >= 0; });
  }
  function update() {
    var matching = 0;
    cards.forEach(function (card) {
      var ok = matches(card);
      if (ok) matching += 1;
      var visible = ok && matching <= shown;
      card.style.display = visible ? "block" : "none";
      if (visible) {
        Array.prototype.forEach.call(card.querySelectorAll("img[data-src]"), function (img) {
          if (!img.getAttribute("src")) img.setAttribute("src", img.getAttribute("data-src"));
        });
      }
    });
    count.textContent = Math.min(matching, shown) + " of " + matching + " matching episodes shown (" +
        cards.length + " in all)";
    more.style.display = matching > shown ? "" : "none";
  }
  // The filters live in the address too (#outcome=...&scan=...&text=...), so that a filtered view can
  // be bookmarked or opened directly.
  function read_hash() {
    var params = new URLSearchParams(window.location.hash.slice(1));
    if (params.has("outcome")) outcome.value = params.get("outcome");
    if (outcome.selectedIndex < 0) outcome.value = "all";
    if (params.has("scan")) scan.value = params.get("scan");
    if (scan.selectedIndex < 0) scan.value = "";
    if (params.has("text")) search.value = params.get("text");
  }
  function write_hash() {
    var params = new URLSearchParams();
    if (outcome.value !== "all") params.set("outcome", outcome.value);
    if (scan.value) params.set("scan", scan.value);
    if (search.value) params.set("text", search.value);
    var hash = params.toString();
    history.replaceState(null, "", hash ? "#" + hash : window.location.pathname + window.location.search);
  }
  function restart() { shown = kPage; write_hash(); update(); }
  outcome.addEventListener("change", restart);
  scan.addEventListener("change", restart);
  search.addEventListener("input", restart);
  more.addEventListener("click", function () { shown += kPage; update(); });
  Array.prototype.forEach.call(document.querySelectorAll("div.pictures img"), function (img) {
    img.addEventListener("error", function () { console.error("avln report: picture failed to load: " + img.src); });
  });
  window.addEventListener("hashchange", function () { read_hash(); shown = kPage; update(); });
  read_hash();
  update();
})();
)js";

}  // namespace avln::pictures::report_assets
