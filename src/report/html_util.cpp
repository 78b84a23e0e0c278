// Implements the HTML helpers of the reports (html_util.hpp).
#include "report/html_util.hpp"

#include <cstdio>

namespace pushview::html {

std::string escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  return o;
}

std::string base64(const std::string& in) {
  static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
    out += tbl[v >> 18 & 63];
    out += tbl[v >> 12 & 63];
    out += tbl[v >> 6 & 63];
    out += tbl[v & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned v = (unsigned char)in[i] << 16;
    out += tbl[v >> 18 & 63];
    out += tbl[v >> 12 & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8;
    out += tbl[v >> 18 & 63];
    out += tbl[v >> 12 & 63];
    out += tbl[v >> 6 & 63];
    out += '=';
  }
  return out;
}

std::string data_uri(const std::string& bytes, const std::string& mime) {
  return "data:" + mime + ";base64," + base64(bytes);
}

std::string num(const std::optional<double>& v, int decimals) {
  if (!v) return "&ndash;";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, *v);
  return buf;
}

std::string signed_num(const std::optional<double>& v, int decimals) {
  if (!v) return "&ndash;";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+.*f", decimals, *v);
  return buf;
}

const std::string& style_block() {
  static const std::string css = R"(<style>
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0;padding:0 24px 40px;color:#1d2330;background:#f6f7f9;max-width:1320px}
h1{font-size:24px;margin:20px 0 4px}h2{font-size:19px;margin:28px 0 8px;border-bottom:2px solid #d9dde5;padding-bottom:4px}
h3{font-size:15px;margin:16px 0 6px}.muted{color:#687083;font-size:13px}
.headline{display:flex;flex-wrap:wrap;gap:10px;margin:12px 0}
.kpi{background:#fff;border:1px solid #d9dde5;border-radius:8px;padding:8px 14px;min-width:120px}
.kpi b{display:block;font-size:22px}.kpi span{font-size:12px;color:#687083}.kpi .ci{display:block;font-size:11px}
table{border-collapse:collapse;background:#fff;font-size:13px;margin:6px 0 12px}
th,td{border:1px solid #d9dde5;padding:4px 8px;text-align:right}th{background:#eef1f5;cursor:pointer;user-select:none}
td:first-child,th:first-child{text-align:left}th.sorted-asc:after{content:" \25B2"}th.sorted-desc:after{content:" \25BC"}
.tables{display:flex;flex-wrap:wrap;gap:18px}.plots{display:flex;flex-wrap:wrap;gap:12px}
.plots img{background:#fff;border:1px solid #d9dde5;border-radius:6px}
.scene{background:#fff;border:1px solid #d9dde5;border-radius:8px;padding:8px 10px;margin:10px 0;display:flex;gap:12px;flex-wrap:wrap}
.scene img{border-radius:4px}.scene .info{font-size:13px;min-width:240px;max-width:360px}
.bad{color:#b3261e;font-weight:600}.good{color:#1b7f3b;font-weight:600}
.fail{background:#fff4f2}.legend span{display:inline-block;margin-right:12px;font-size:12px}
.sw{display:inline-block;width:10px;height:10px;margin-right:4px;vertical-align:middle;border:1px solid #999}
</style>
)";
  return css;
}

const std::string& sort_script() {
  static const std::string js = R"(<script>
document.querySelectorAll('table.sortable th').forEach(function(th){th.addEventListener('click',function(){
var t=th.closest('table'),b=t.tBodies[0],i=Array.prototype.indexOf.call(th.parentNode.children,th),asc=!th.classList.contains('sorted-asc');
t.querySelectorAll('th').forEach(function(h){h.classList.remove('sorted-asc','sorted-desc')});th.classList.add(asc?'sorted-asc':'sorted-desc');
var k=function(r){var s=r.children[i].getAttribute('data-v')||r.children[i].textContent,n=parseFloat(s);return isNaN(n)?s:n};
Array.from(b.rows).sort(function(x,y){var a=k(x),c=k(y);return (a<c?-1:a>c?1:0)*(asc?1:-1)}).forEach(function(r){b.appendChild(r)});});});
</script>
)";
  return js;
}

}  // namespace pushview::html
