// world module
