#include "http/errors.h"

#include <cstdio>

namespace hexplan::http {

ApiError bad_request(const std::string& message, const std::string& field) {
  return ApiError(400, "bad_request", field.empty() ? message : field + ": " + message, field);
}
ApiError invalid_field(const std::string& field, const std::string& message) {
  return ApiError(400, "invalid_field", field.empty() ? message : field + ": " + message, field);
}
ApiError invalid_field(const io::InputError& e) { return ApiError(400, "invalid_field", e.message(), e.field()); }
ApiError not_found(const std::string& message) { return ApiError(404, "not_found", message); }
ApiError conflict(const std::string& message) { return ApiError(409, "conflict", message); }
ApiError unprocessable(const std::string& field, const std::string& message) {
  return ApiError(422, "unprocessable", field.empty() ? message : field + ": " + message, field);
}

std::string dump_json(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(dump_json(body), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& code, const std::string& message,
                const std::string& field) {
  json err = {{"code", code}, {"message", message}};
  if (!field.empty()) err["field"] = field;
  send_json(res, status, {{"error", err}});
}

void send_error(httplib::Response& res, const ApiError& e) { send_error(res, e.status(), e.code(), e.message(), e.field()); }

namespace {
void log_internal(const httplib::Request& req, const char* what) {
  std::fprintf(stderr, "hexplan serve: internal error on %s %s: %s\n", req.method.c_str(), req.path.c_str(), what);
}
}  // namespace

httplib::Server::Handler guarded(std::function<void(const httplib::Request&, httplib::Response&)> handler) {
  return [handler = std::move(handler)](const httplib::Request& req, httplib::Response& res) {
    try {
      handler(req, res);
    } catch (const ApiError& e) {
      send_error(res, e);
    } catch (const io::InputError& e) {
      send_error(res, invalid_field(e));
    } catch (const std::exception& e) {
      log_internal(req, e.what());
      send_error(res, 500, "internal", "internal server error");
    } catch (...) {
      log_internal(req, "unknown exception");
      send_error(res, 500, "internal", "internal server error");
    }
  };
}

void exception_to_500(const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
  try {
    if (ep) std::rethrow_exception(ep);
    log_internal(req, "unknown exception");
  } catch (const std::exception& e) {
    log_internal(req, e.what());
  } catch (...) {
    log_internal(req, "unknown exception");
  }
  res.headers.erase("EXCEPTION_WHAT");
  send_error(res, 500, "internal", "internal server error");
}

}  // namespace hexplan::http
