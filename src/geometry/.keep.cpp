// geometry module
