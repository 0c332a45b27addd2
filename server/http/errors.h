#pragma once
// API errors: every failure a client can cause is an ApiError (HTTP status, a stable code
// from docs/api.md, a message that names the offending field). Handlers throw them; the
// route wrapper turns them, and anything unexpected, into `{"error": {...}}` responses.
// Unexpected exceptions become a JSON 500 whose message never carries exception text.
#include <Eigen/Core>  // before httplib.h (its <resolv.h> defines _res, which breaks Eigen)

#include "io/json_codec.h"

#include <httplib.h>

#include <functional>
#include <stdexcept>
#include <string>

namespace hexplan::http {

using io::json;

class ApiError : public std::runtime_error {
public:
  ApiError(int status, std::string code, const std::string& message, std::string field = {})
      : std::runtime_error(message), status_(status), code_(std::move(code)), field_(std::move(field)), message_(message) {}
  int status() const { return status_; }
  const std::string& code() const { return code_; }
  const std::string& field() const { return field_; }
  // The whole message (what() stops at a NUL a client may have sent, e.g. in a name).
  const std::string& message() const { return message_; }

private:
  int status_;
  std::string code_;
  std::string field_;
  std::string message_;
};

// The common errors, by docs/api.md's table.
ApiError bad_request(const std::string& message, const std::string& field = {});     // 400 bad_request
ApiError invalid_field(const std::string& field, const std::string& message);        // 400 invalid_field
ApiError invalid_field(const io::InputError& e);                                     // 400 invalid_field
ApiError not_found(const std::string& message);                                      // 404
ApiError conflict(const std::string& message);                                       // 409
ApiError unprocessable(const std::string& field, const std::string& message);        // 422

// Serializes for the wire: invalid UTF-8 (e.g. from a URL) is replaced, never thrown on.
std::string dump_json(const json& j);

void send_json(httplib::Response& res, int status, const json& body);
void send_error(httplib::Response& res, int status, const std::string& code, const std::string& message,
                const std::string& field = {});
void send_error(httplib::Response& res, const ApiError& e);

// Wraps a route: ApiError and io::InputError become their JSON errors, anything else a
// JSON 500 (the exception text goes to the server's stderr, never to the client).
httplib::Server::Handler guarded(std::function<void(const httplib::Request&, httplib::Response&)> handler);

// The last-resort handler for httplib (exceptions outside guarded routes).
void exception_to_500(const httplib::Request& req, httplib::Response& res, std::exception_ptr ep);

}  // namespace hexplan::http
